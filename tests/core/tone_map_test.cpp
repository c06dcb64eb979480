// The tone map operators against values worked out by hand from their published formulas
// (core/tone_map.h), and the properties a picture relies on: PBR Neutral keeps colours below
// its compression start as they are (less the small offset), every operator is monotonic, and
// none of them clips a white surface that is brighter than 1 to a flat 1.
#include <gtest/gtest.h>

#include "core/tone_map.h"

namespace morph {
namespace {

void expectNear(glm::vec3 actual, glm::vec3 expected, float tolerance = 1e-5f) {
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(actual[c], expected[c], tolerance) << "component " << c;
    }
}

TEST(ToneMapTest, namesRoundTrip) {
    for (ToneMap toneMap : kToneMaps) {
        EXPECT_EQ(parseToneMap(toString(toneMap)), toneMap);
    }
    EXPECT_EQ(parseToneMap("reinhard"), std::nullopt);
    EXPECT_STREQ(toString(ToneMap::Neutral), "neutral");
}

TEST(ToneMapTest, pbrNeutralMatchesTheFormula) {
    // Below the compression start only the offset 0.04 (min >= 0.08) is removed.
    expectNear(toneMapPbrNeutral({0.5f, 0.3f, 0.2f}), {0.46f, 0.26f, 0.16f});
    // A dark minimum: offset x - 6.25 x^2 = 0.05 - 0.015625 = 0.034375, and the peak 1.965625
    // is compressed to 1 - 0.0576 / 1.445625 = 0.960156.
    expectNear(toneMapPbrNeutral({0.05f, 0.5f, 2.0f}), {0.132465f, 0.323471f, 0.960156f});
    // Grey 1.5: 1.46 -> 1 - 0.0576 / 0.94, and grey stays grey.
    expectNear(toneMapPbrNeutral(glm::vec3(1.5f)), glm::vec3(0.938723f));
    expectNear(toneMapPbrNeutral(glm::vec3(0.9f)), glm::vec3(0.830588f));
}

TEST(ToneMapTest, acesHillMatchesTheFormula) {
    // Mid grey 0.18 with the 1/0.6 boost, and white 1 (AP1 rows sum to 1, so greys stay grey).
    expectNear(toneMapAcesHill(glm::vec3(0.18f)), glm::vec3(0.213105f), 2e-5f);
    expectNear(toneMapAcesHill(glm::vec3(1.0f)), glm::vec3(0.763397f), 2e-5f);
    expectNear(toneMapAcesHill({1.0f, 0.2f, 0.1f}), {0.868618f, 0.291135f, 0.137238f}, 2e-5f);
}

TEST(ToneMapTest, exposureScalesBeforeTheOperatorAndNoneOnlyClamps) {
    expectNear(applyToneMap(ToneMap::None, 0.0f, {0.25f, 1.5f, -0.5f}), {0.25f, 1.0f, 0.0f});
    expectNear(applyToneMap(ToneMap::None, 1.0f, glm::vec3(0.25f)), glm::vec3(0.5f));
    expectNear(applyToneMap(ToneMap::Neutral, -1.0f, glm::vec3(3.0f)),
               toneMapPbrNeutral(glm::vec3(1.5f)));
    expectNear(applyToneMap(ToneMap::Aces, 2.0f, glm::vec3(0.25f)), toneMapAcesHill(glm::vec3(1)));
}

TEST(ToneMapTest, brightWhiteKeepsItsGradient) {
    // The lit white sphere's radiance spans about 0.2 .. 2: clamping flattens everything above 1,
    // the operators keep every step distinct and below 1.
    for (ToneMap toneMap : {ToneMap::Neutral, ToneMap::Aces}) {
        float previous = -1.0f;
        for (float v = 0.0f; v <= 4.0f; v += 0.05f) {
            const float mapped = applyToneMap(toneMap, 0.0f, glm::vec3(v)).g;
            EXPECT_GT(mapped, previous) << toString(toneMap) << " at " << v;
            EXPECT_LT(mapped, 1.0f) << toString(toneMap) << " at " << v;
            previous = mapped;
        }
    }
    EXPECT_EQ(applyToneMap(ToneMap::None, 0.0f, glm::vec3(1.2f)).g,
              applyToneMap(ToneMap::None, 0.0f, glm::vec3(2.0f)).g);
}

}  // namespace
}  // namespace morph
