// OBJ input: a neutral mesh and its target poses (--target, in order), as one instance at the
// origin. Over one period T the weights run through the targets in sequence: the period is split
// into K equal intervals and interval i cross-fades from pose i-1 to pose i, with the
// fraction f = (t mod T) / T (R. Radkowski, "Animations", Iowa State University, ME/CprE/ComS
// 557; the formulas are in docs/FORMULAS.md). --ping-pong mirrors f to 0 -> 1 -> 0.
#include <cstdio>

#include "app/exit_status.h"
#include "app/morph_source.h"
#include "core/timing.h"
#include "io/obj_loader.h"

namespace morph::app {

namespace {

constexpr double kDefaultPeriodSeconds = 2.0;

class ObjSource final : public MorphSource {
public:
    ObjSource(const SourceArgs& args, MorphMesh mesh)
        : MorphSource(InputKind::Obj, args.path),
          mMesh(std::move(mesh)),
          mPingPong(args.pingPong),
          mPeriodSeconds(args.periodSeconds.value_or(kDefaultPeriodSeconds)) {
        mInstances = {&mMesh};
        mTargetNames = args.targetPaths;
        mDuration = mMesh.targetCount() > 0 ? mPeriodSeconds : 0.0;
        mLoop = true;
        finishInstances();
    }

    std::vector<std::string> describeLines() const override {
        std::vector<std::string> lines;
        lines.push_back("kind: " + std::string(describe(kind())));
        lines.push_back("mesh: " + std::to_string(mMesh.fileVertexCount()) + " vertices, " +
                        std::to_string(mMesh.triangleIndices.size() / 3) + " triangles, " +
                        std::to_string(mMesh.targetCount()) + " target(s)");
        for (size_t k = 0; k < mTargetNames.size(); ++k) {
            lines.push_back("  target " + std::to_string(k) + " '" + mTargetNames[k] + "'");
        }
        if (mMesh.targetCount() == 0) {
            lines.push_back("timing: none (a mesh without targets is drawn as it is)");
            return lines;
        }
        char timing[128];
        std::snprintf(timing, sizeof(timing), "timing: a loop of %.6g s through the targets%s",
                      mPeriodSeconds, mPingPong ? ", ping-pong" : "");
        lines.push_back(timing);
        return lines;
    }

protected:
    FrameInput evaluate(double t) const override {
        double u = loopFraction(t, mPeriodSeconds);
        if (mPingPong) {
            u = pingPong(u);
        }
        FrameInput input;
        input.time = t;
        input.weights.push_back(sequenceWeights(u, mMesh.targetCount()));
        input.models.push_back(glm::mat4(1.0f));
        return input;
    }

private:
    MorphMesh mMesh;
    bool mPingPong;
    double mPeriodSeconds;
};

}  // namespace

std::unique_ptr<MorphSource> openObjSource(const SourceArgs& args) {
    std::string error;
    std::optional<MorphMesh> mesh =
        io::loadObjMorphSet(args.path, args.targetPaths, &error, args.limits.obj);
    if (!mesh) {
        printError(withKindFound(args.path, error));
        return nullptr;
    }
    return std::make_unique<ObjSource>(args, std::move(*mesh));
}

}  // namespace morph::app
