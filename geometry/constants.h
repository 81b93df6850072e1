#pragma once
/// \file constants.h
/// \brief The one definition of pi (C++17 has no std::numbers).

namespace soma::geometry {

inline constexpr double kPi = 3.14159265358979323846;

} // namespace soma::geometry
