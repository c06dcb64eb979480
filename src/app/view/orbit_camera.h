// The view's mouse camera: orbit, pan and zoom on top of a framing camera (the one `render` uses
// for the same input and size), so with no input the window shows exactly the headless frame.
// The orbit pivot lies on the framing camera's view axis at its focusDistance (the framed
// points' depth centre, core/camera.h). The view frames the union of the frames that
// `render --frames kViewFramingFrames` draws, so the animation stays in view while it plays.
#pragma once

#include <cstdint>

#include "core/camera.h"

namespace morph::app::view {

enum class UpAxis { Y, Z };

inline constexpr uint32_t kViewFramingFrames = 32;

class OrbitCamera {
public:
    // The framing camera; the user's orbit, pan and zoom are kept across calls (a resize
    // re-frames for the new aspect ratio without losing them).
    void setFraming(const Camera& framing);
    // Back to the framing camera (the `R` key).
    void reset();

    // Mouse drags in pixels of a window `viewHeight` tall: a full-height drag turns by 180
    // degrees, and pans by the height the pivot's plane shows.
    void orbit(float dxPixels, float dyPixels, float viewHeight);
    void pan(float dxPixels, float dyPixels, float viewHeight);
    // Wheel steps: each step moves 10 % of the distance closer (positive) or farther.
    void zoom(float steps);

    // Z up: the world is turned so +Z points up the screen (a -90 degree turn about X).
    void setUpAxis(UpAxis up) { mUp = up; }
    UpAxis upAxis() const { return mUp; }

    // The columns the picture is framed in, as fractions [left, right] of the window's width
    // (default the whole window): the view frames the model beside its panel. camera()'s
    // projection then maps the framing camera's x range onto those columns,
    //     x_clip' = (right - left) x_clip + (left + right - 1) w_clip,
    // which leaves y and depth alone; the framing itself is made for that part's aspect ratio.
    void setScreenColumns(float left, float right);

    Camera camera() const;

private:
    Camera mFraming;
    float mDistance = 1.0f;  // eye to pivot
    float mNear = 0.1f;
    float mFar = 10.0f;
    bool mFinitePerspective = true;  // false: the framing's depth range is kept as it is
    float mYaw = 0.0f;               // radians about the up axis
    float mPitch = 0.0f;             // radians about the view's x axis
    float mPanX = 0.0f;              // view-space offsets of the pivot
    float mPanY = 0.0f;
    float mZoom = 1.0f;  // distance factor
    UpAxis mUp = UpAxis::Y;
    float mLeft = 0.0f;
    float mRight = 1.0f;
};

}  // namespace morph::app::view
