// Easing: how the fraction inside a keyframe interval turns into progress (R. Radkowski,
// "Animations", the "Acceleration" slides; docs/FORMULAS.md). Every function maps [0, 1] onto [0,
// 1] with E(0) = 0 and E(1) = 1:
//   linear      E(u) = u
//   in          E(u) = 1 - cos(u·π/2)        speeds up (increasing frame spacing)
//   out         E(u) = sin(u·π/2)            slows down
//   inout       E(u) = (1 - cos(u·π)) / 2    speeds up, then slows down
//   smoothstep  E(u) = 3u² - 2u³
//   cubic       E(u) = 4u³ for u < ½, else 1 - (-2u + 2)³ / 2   (cubic ease-in-out)
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace morph {

enum class Ease { Linear, In, Out, InOut, Smoothstep, Cubic };

// Names as the scene file spells them: "linear", "in", "out", "inout", "smoothstep", "cubic".
const char* toString(Ease ease);
std::optional<Ease> parseEase(std::string_view name);

// E(u); u is clamped to [0, 1] first.
double applyEase(Ease ease, double u);

// dE/du at u in [0, 1] (one-sided at the ends).
double easeDerivative(Ease ease, double u);

// d²E/du² at u in [0, 1] (one-sided at the ends; cubic's jumps at u = 1/2, where the value for
// u >= 1/2 is returned).
double easeSecondDerivative(Ease ease, double u);

// In-between frame times for n frames between keys at t1 and t2:
//   t_i = t1 + (t2 - t1) · E(i / (n + 1)),  i = 1..n
// With E = linear this is the constant spacing Δt = (t2 - t1) / (n + 1).
std::vector<double> inbetweenFrameTimes(double t1, double t2, uint32_t n, Ease ease);

}  // namespace morph
