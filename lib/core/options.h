// Helpers for Options::Validate(): each names the field, its value and the rule it breaks.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "core/geometry.h"

namespace imaginav {

// `owner` names where options come from, e.g. "laser options"; it becomes the error's file part.
void RequireFinite(const std::string& owner, const std::string& field, double v);
void RequirePositive(const std::string& owner, const std::string& field, double v);
void RequireNonNegative(const std::string& owner, const std::string& field, double v);
void RequireRange(const std::string& owner, const std::string& field, double v, double lo,
                  double hi);
// Throws ValidationError "expected a, b or c" unless `value` is one of `choices`.
void RequireOneOf(const std::string& owner, const std::string& field, const std::string& value,
                  const std::vector<std::string>& choices);
void RequireIntRange(const std::string& owner, const std::string& field, long long v, long long lo,
                     long long hi);

// "x,y,theta" -> Pose2; throws ValidationError naming `field`.
// Prints a warning naming radians when |theta| > 2 pi (degrees given by mistake).
Pose2 ParsePose(const std::string& text, const std::string& field);
// "x,y" -> Point2; throws ValidationError naming `field`.
Point2 ParsePoint(const std::string& text, const std::string& field);

}  // namespace imaginav
