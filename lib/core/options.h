// Helpers for Options::Validate(): each names the field, its value and the rule it breaks.
#pragma once

#include <string>

#include "core/error.h"

namespace imaginav {

// `owner` names where options come from, e.g. "laser options"; it becomes the error's file part.
void RequireFinite(const std::string& owner, const std::string& field, double v);
void RequirePositive(const std::string& owner, const std::string& field, double v);
void RequireNonNegative(const std::string& owner, const std::string& field, double v);
void RequireRange(const std::string& owner, const std::string& field, double v, double lo,
                  double hi);
void RequireIntRange(const std::string& owner, const std::string& field, long long v, long long lo,
                     long long hi);

}  // namespace imaginav
