#pragma once
// The physical plausibility limits a model must meet to load
// (docs/model-format.md "Plausibility limits", which gives the reason for
// each). Most are ratios, so one table fits a 10 g bird and a 1000 t
// dinosaur. M is the total mass, h the leg length, g0 standard gravity
// (a fixed scale, so a model with gravity 0 is still bounded). The
// committed models and campaign records sit well inside every limit
// (tests/model/plausibility_test.cpp loads them all).
#include <cstddef>

namespace strider::limits {

inline constexpr double kStandardGravity_m_s2 = 9.81;  // g0

// Simulated steps of one evaluation: every start speed x every step
// factor x time_limit_s / step. About a minute of one core.
inline constexpr double kMaxStepsPerEvaluation = 1e7;
inline constexpr double kMaxTimeLimit_s = 60;
inline constexpr double kMaxStep_s = 0.01;
inline constexpr double kMaxGravity_m_s2 = 10 * kStandardGravity_m_s2;

inline constexpr double kMinTotalMass_kg = 0.01;
inline constexpr double kMaxTotalMass_kg = 1e6;
// M / h^3 (kg/m^3).
inline constexpr double kMinBulk_kg_m3 = 1;
inline constexpr double kMaxBulk_kg_m3 = 2e4;
// Segment mass / M.
inline constexpr double kMinSegmentMassFraction = 1e-4;
// Segment inertia / (m L^2).
inline constexpr double kMinInertiaRatio = 1e-3;
inline constexpr double kMaxInertiaRatio = 1;
// Segment length / h.
inline constexpr double kMinSegmentLengthRatio = 0.01;
inline constexpr double kMaxSegmentLengthRatio = 20;
// A centre of mass, joint anchor, muscle attachment, wrap centre or contact
// at most this many segment lengths from the segment's midpoint.
inline constexpr double kMaxPointReach = 2;
// Wrap radius / h.
inline constexpr double kMinWrapRadiusRatio = 1e-3;
inline constexpr double kMaxWrapRadiusRatio = 0.5;

// F0 x fibre length / M (J/kg): at most sigma_max / rho, the work of one
// shortening of a muscle as heavy as the whole body at 1 MPa
// (sigma_max; 3-5x the highest measured vertebrate stress) and
// 1060 kg/m^3 (rho).
inline constexpr double kMaxMuscleStress_pa = 1e6;
inline constexpr double kMuscleDensity_kg_m3 = 1060;
// Fibre and tendon slack length / h.
inline constexpr double kMinMuscleLengthRatio = 1e-3;
inline constexpr double kMaxMuscleLengthRatio = 5;
inline constexpr double kMinVmax_per_s = 0.5;  // fibre lengths per second
inline constexpr double kMaxVmax_per_s = 50;
inline constexpr double kMinStrainAtFmax = 1e-3;
inline constexpr double kMaxStrainAtFmax = 10;
inline constexpr double kMinCurvatureK = 0.01;
inline constexpr double kMaxCurvatureK = 10;

// Contact stiffness k h / (M g0): the whole weight sinks the contact by
// between 1e-6 h and 0.1 h.
inline constexpr double kMinContactStiffnessRatio = 10;
inline constexpr double kMaxContactStiffnessRatio = 1e6;
// Contact damping ratio c / (2 sqrt(k M)).
inline constexpr double kMaxContactDampingRatio = 100;
inline constexpr double kMaxFriction = 10;

// Start: Froude number of the start-pose rule, and the start kinetic
// energy (at the largest start speed factor) / (M g0 h): 50 is the whole
// body moving at Froude number 100, v = 10 sqrt(g0 h).
inline constexpr double kMaxStartFroude = 100;
inline constexpr double kMaxStartKineticEnergyRatio = 50;
// Explicit start state: contractile length / fibre length, and path
// velocity / sqrt(g0 h).
inline constexpr double kMaxStartFibreStretch = 10;
inline constexpr double kMaxStartPathSpeedRatio = 20;

}  // namespace strider::limits
