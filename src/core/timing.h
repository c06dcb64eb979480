// Turning time into blend weights (R. Radkowski, "Animations", ISU ME/CprE/ComS 557,
// "Calculating f"; docs/FORMULAS.md):
//     i   = floor(t / t_interval)      the number of past intervals
//     t_c = t - t_interval * i         the time inside the current interval
//     f   = t_c / t_interval           the fraction in [0, 1)
#pragma once

#include <cstdint>
#include <vector>

namespace morph {

struct IntervalFraction {
    int64_t interval;  // i
    double fraction;   // f in [0, 1)
};

// The three steps above for a time t >= 0 and an interval length > 0. Negative times wrap
// the same way (floor, not truncation), so the fraction always lies in [0, 1).
IntervalFraction intervalFraction(double timeSeconds, double intervalSeconds);

// f = (t mod T) / T for a loop of period T.
inline double loopFraction(double timeSeconds, double periodSeconds) {
    return intervalFraction(timeSeconds, periodSeconds).fraction;
}

// Maps u in [0, 1) to 0 -> 1 -> 0, so a looping animation returns to its start without a jump.
double pingPong(double u);

// The weights for a sequence through K targets over one period, u in [0, 1]: the period is split
// into K equal intervals, and in interval i the blend cross-fades from target i-1 to target i
// (from the neutral mesh when i = 0). For K = 1 this is simply w_0 = u = f.
std::vector<float> sequenceWeights(double u, uint32_t targetCount);

// The loop rule every track shares (scene transform and weight tracks, glTF animations, OBJ
// pose sequences): t wrapped into [start, start + duration), so t and t + duration are the same
// instant. A non-finite t has no phase and maps to start; so does every t when duration is not
// positive and finite.
double wrapLoopTime(double timeSeconds, double startSeconds, double durationSeconds);

// The time of frame j of frameCount over [start, start + duration]. A loop spreads the frames
// over one period without repeating the first, t_j = start + j * duration / N (frame N would be
// frame 0 of the next period); an open sequence shows both ends,
// t_j = start + j * duration / (N - 1). One frame, or no duration, is the start.
double sequenceFrameTime(uint32_t frame, uint32_t frameCount, double startSeconds,
                         double durationSeconds, bool loop);

// The looping form from time 0: t_j = j * T / frameCount.
inline double frameTime(uint32_t frame, uint32_t frameCount, double periodSeconds) {
    return sequenceFrameTime(frame, frameCount, 0.0, periodSeconds, true);
}

}  // namespace morph
