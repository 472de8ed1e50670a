#pragma once
// A JSON document written as nlohmann's dump(2) writes it, with its large arrays streamed.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "dobtc/atomic_file.hpp"

namespace dobtc::api_internal {

/// A JSON document written as nlohmann's dump(2) would write it, with its two large arrays
/// (plant draws, rollouts) streamed element by element into an OutputFile instead of held as
/// one tree (a million rollouts is gigabytes of tree: the probe ran out of memory there).
/// The document's keys are set in `doc`; the streamed ones hold Slot(name) until written.
class StreamedJson {
 public:
  explicit StreamedJson(const std::string& path) : out_(path) {}
  static std::string Slot(const std::string& name) { return "\x01" + name; }
  /// Writes `doc` up to `name`'s slot (the first call: from the start).
  void Until(const nlohmann::ordered_json& doc, const std::string& name);
  /// One element of the array being streamed (a value of the top-level object's key).
  void Element(const nlohmann::ordered_json& e);
  void EndArray();
  /// A value in place of the slot just reached.
  void Value(const nlohmann::ordered_json& v);
  void Finish();

 private:
  OutputFile out_;
  std::string text_;
  std::size_t pos_ = 0;
  bool first_ = true;
};

}  // namespace dobtc::api_internal
