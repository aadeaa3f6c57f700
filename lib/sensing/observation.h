// What an imagination model sees (model metadata `observation:`; sensing/memory.h describes the
// kinds). Standard library only, so that the dataset format can name it.
#pragma once

#include <string>
#include <vector>

namespace imaginav::sensing {

enum class ObservationKind { kScan, kMemory };
// scan, memory: the names in the enum's order (the option tables take them).
const std::vector<std::string>& ObservationKindNames();
const char* ObservationKindName(ObservationKind k);
// scan | memory; throws ValidationError naming `source` and `field`.
ObservationKind ParseObservationKind(const std::string& text, const std::string& source,
                                     const std::string& field);

struct ObservationSpec {
  ObservationKind kind = ObservationKind::kScan;
  int size = 60;          // window [cells]: 60 or 100
  double memory_s = 0.0;  // memory: seconds of scans kept, > 0; scan: 0
  bool operator==(const ObservationSpec& o) const {
    return kind == o.kind && size == o.size && memory_s == o.memory_s;
  }
  bool operator!=(const ObservationSpec& o) const { return !(*this == o); }
  // e.g. "scan 60", "memory 100 (4 s)"
  std::string Describe() const;
  // Throws ValidationError naming `source` and `field` (size, memory_s).
  void Validate(const std::string& source, const std::string& field) const;
};

}  // namespace imaginav::sensing
