// `render`'s and `view`'s view options: where the camera is, which way is up, and what the
// background is. Only parsing and range checks live here; core/camera.h places the camera.
#include <charconv>
#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "app/commands.h"

namespace morph::app {

namespace {

// Finite numbers separated by `separator`, `minCount`..`maxCount` of them; *error names the
// option and quotes the text otherwise.
std::optional<std::vector<double>> parseNumbers(std::string_view text, const std::string& option,
                                                size_t minCount, size_t maxCount,
                                                const char* expected, std::string* error) {
    std::vector<double> values;
    const std::string quoted = option + " '" + std::string(text) + "'";
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        const std::string_view item =
            text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
        double value = 0.0;
        const char* end = item.data() + item.size();
        const auto [ptr, ec] = std::from_chars(item.data(), end, value);
        if (item.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
            *error = quoted + ": '" + std::string(item) + "' is not a finite number (expected " +
                     expected + ")";
            return std::nullopt;
        }
        values.push_back(value);
        if (comma == std::string_view::npos) {
            break;
        }
        start = comma + 1;
    }
    if (values.size() < minCount || values.size() > maxCount) {
        *error = quoted + ": expected " + expected;
        return std::nullopt;
    }
    return values;
}

// Beyond this a coordinate or distance is a typo, and float32 view matrices lose every digit.
constexpr double kMaxCoordinate = 1e15;

std::string formatted(double value) {
    char text[32];
    std::snprintf(text, sizeof(text), "%g", value);
    return text;
}

}  // namespace

void ViewOptions::add(CLI::App* command) {
    command
        ->add_option("--up", mUpText,
                     "The model's up axis; the picture is turned so that it points up")
        ->check(CLI::IsMember({"y", "z", "-y", "-z"}))
        ->capture_default_str();
    mCamera = command
                  ->add_option("--camera", mCameraText,
                               "Orbit the centre of what is drawn: YAW degrees about the up axis "
                               "(0 looks from +Z, 90 from +X), PITCH degrees above the horizon "
                               "(-90..90), and DISTANCE (> 0) from the centre; without DISTANCE "
                               "the camera is fitted to what is drawn (default 30,20)")
                  ->type_name("YAW,PITCH[,DISTANCE]");
    mLookAt = command
                  ->add_option("--look-at", mLookAtText,
                               "Place the eye at EYE looking at TARGET, each x,y,z in the "
                               "(turned) world, e.g. 0,1,5:0,0,0")
                  ->type_name("EYE:TARGET");
    mLookAt->excludes(mCamera);
    CLI::Option* fov =
        command->add_option("--fov", mFovDegrees, "Vertical field of view in degrees, in (0, 180)")
            ->type_name("DEGREES")
            ->capture_default_str();
    mBackground =
        command
            ->add_option("--background", mBackgroundText,
                         "Background colour, components in 0..1 as written to the PNG "
                         "(0.5 is 128); A = 0 writes a transparent PNG (default 0.11,0.12,0.15,1)")
            ->type_name("R,G,B[,A]");
    mGltfCameraOption =
        command
            ->add_option("--gltf-camera", mGltfCamera,
                         "glTF input: view through the file's camera N (perspective or "
                         "orthographic, placed by its node)")
            ->type_name("N");
    mGltfCameraOption->excludes(mCamera)->excludes(mLookAt)->excludes(fov);
    std::vector<std::string> shadings;
    for (render::Shading each : render::kShadings) {
        shadings.emplace_back(render::toString(each));
    }
    command
        ->add_option("--shading", mShadingText,
                     "What the surface shows: lit; normals (the morphed world normal as "
                     "0.5 + 0.5 n); wireframe (the triangle edges); uv (TEXCOORD_0: fract(u, v) "
                     "in red, green, a checker in blue; flat grey without one); weights (each "
                     "vertex's displacement |sum w_k d_k|, black where no target moves to pale "
                     "yellow at the largest over the frames drawn)")
        ->check(CLI::IsMember(shadings))
        ->capture_default_str();
}

bool ViewOptions::finish(SourceArgs& source, std::string* error) {
    source.up = mUpText == "z"    ? UpAxis::PositiveZ
                : mUpText == "-z" ? UpAxis::NegativeZ
                : mUpText == "-y" ? UpAxis::NegativeY
                                  : UpAxis::PositiveY;
    if (mCamera->count() > 0) {
        const auto values =
            parseNumbers(mCameraText, "--camera", 2, 3, "YAW,PITCH or YAW,PITCH,DISTANCE", error);
        if (!values) {
            return false;
        }
        const double yaw = (*values)[0];
        const double pitch = (*values)[1];
        if (std::abs(yaw) > 1e6) {
            *error = "--camera '" + mCameraText + "': YAW " + formatted(yaw) +
                     " is outside [-1e6, 1e6] degrees";
            return false;
        }
        if (pitch < -90.0 || pitch > 90.0) {
            *error = "--camera '" + mCameraText + "': PITCH " + formatted(pitch) +
                     " is outside [-90, 90] degrees";
            return false;
        }
        if (values->size() == 3) {
            const double distance = (*values)[2];
            if (!(distance > 0.0) || distance > kMaxCoordinate) {
                *error = "--camera '" + mCameraText + "': DISTANCE " + formatted(distance) +
                         " must be > 0 and at most " + formatted(kMaxCoordinate);
                return false;
            }
            view.distance = static_cast<float>(distance);
        }
        view.yawDegrees = yaw;
        view.pitchDegrees = pitch;
    }
    if (mLookAt->count() > 0) {
        const size_t colon = mLookAtText.find(':');
        if (colon == std::string::npos || mLookAtText.find(':', colon + 1) != std::string::npos) {
            *error = "--look-at '" + mLookAtText + "': expected EYE:TARGET, each x,y,z";
            return false;
        }
        glm::dvec3 points[2];
        for (int i = 0; i < 2; ++i) {
            const std::string_view part =
                std::string_view(mLookAtText)
                    .substr(i == 0 ? 0 : colon + 1, i == 0 ? colon : std::string::npos);
            const auto values = parseNumbers(part, "--look-at", 3, 3,
                                             i == 0 ? "EYE as x,y,z" : "TARGET as x,y,z", error);
            if (!values) {
                return false;
            }
            for (int c = 0; c < 3; ++c) {
                if (std::abs((*values)[c]) > kMaxCoordinate) {
                    *error = "--look-at '" + mLookAtText + "': " + formatted((*values)[c]) +
                             " is outside [-1e15, 1e15]";
                    return false;
                }
                points[i][c] = (*values)[c];
            }
        }
        if (points[0] == points[1]) {
            *error = "--look-at '" + mLookAtText + "': EYE and TARGET are the same point";
            return false;
        }
        view.lookAt = std::make_pair(points[0], points[1]);
    }
    if (!(mFovDegrees > 0.0f && mFovDegrees < 180.0f)) {
        *error = "--fov " + formatted(static_cast<double>(mFovDegrees)) +
                 ": the field of view must be in (0, 180) degrees";
        return false;
    }
    view.fovDegrees = mFovDegrees;
    if (mBackground->count() > 0) {
        const auto values = parseNumbers(mBackgroundText, "--background", 3, 4,
                                         "R,G,B or R,G,B,A, each in 0..1", error);
        if (!values) {
            return false;
        }
        for (size_t c = 0; c < values->size(); ++c) {
            if ((*values)[c] < 0.0 || (*values)[c] > 1.0) {
                *error = "--background '" + mBackgroundText + "': " + formatted((*values)[c]) +
                         " is outside 0..1";
                return false;
            }
            background[c] = static_cast<float>((*values)[c]);
        }
        background[3] = values->size() == 4 ? static_cast<float>((*values)[3]) : 1.0f;
    }
    shading = *render::parseShading(mShadingText);
    if (mGltfCameraOption->count() > 0) {
        if (mGltfCamera < 0) {
            *error =
                "--gltf-camera " + std::to_string(mGltfCamera) + ": a camera index is 0 or more";
            return false;
        }
        source.gltfCamera = mGltfCamera;
    }
    return true;
}

}  // namespace morph::app
