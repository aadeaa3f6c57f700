// Errors of bad user input. A broken invariant aborts (IMAGINAV_CHECK); bad input throws one of
// the typed exceptions below, which carry the file, the field and the offending value so that a
// tool can print one clear line and exit with status 2.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace imaginav {

// Base of every error caused by what a user gave us (files, options, flags).
// what() reads "<file>: <field> = <value>: <reason>"; empty parts are left out, and the value is
// shown on one line (newlines as \n) and cut after 160 characters, with its length.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string value, const std::string& reason);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, field_, value_, reason_;
};

// A file that cannot be read, written or created.
class IoError : public InputError {
  using InputError::InputError;
};

// A file whose syntax is broken (malformed YAML, bad magic, truncated binary).
class ParseError : public InputError {
  using InputError::InputError;
};

// A value that parses but breaks a rule (out of range, non-finite, unknown name, bad geometry).
class ValidationError : public InputError {
  using InputError::InputError;
};

// Formats a double compactly and exactly enough for messages.
std::string FormatValue(double v);

// " (did you mean 'x'?)" for the name in `names` nearest to `given` (at most a third of its
// letters edited, Levenshtein), or "" when none is that near.
std::string DidYouMean(const std::string& given, const std::vector<std::string>& names);

[[noreturn]] void CheckFailed(const char* expr, const char* file, int line, const std::string& msg);

}  // namespace imaginav

// Invariant check that stays on in release builds: a failure is a bug, not bad input.
#define IMAGINAV_CHECK(cond, msg)                                         \
  do {                                                                    \
    if (!(cond)) ::imaginav::CheckFailed(#cond, __FILE__, __LINE__, msg); \
  } while (0)
