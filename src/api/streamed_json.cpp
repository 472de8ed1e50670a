// StreamedJson (streamed_json.hpp).

#include "streamed_json.hpp"

#include <stdexcept>

namespace dobtc::api_internal {
namespace {

/// `text` with `n` spaces after each of its newlines: a value dumped on its own (dump(2)),
/// placed where a deeper one of the same document would be.
std::string Indented(const std::string& text, std::size_t n) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    out += c;
    if (c == '\n') out.append(n, ' ');
  }
  return out;
}

}  // namespace

void StreamedJson::Until(const nlohmann::ordered_json& doc, const std::string& name) {
  if (text_.empty()) text_ = doc.dump(2);
  const std::string slot = nlohmann::ordered_json(Slot(name)).dump();
  const std::size_t at = text_.find(slot, pos_);
  if (at == std::string::npos) throw std::logic_error("StreamedJson: no slot " + name);
  out_.Write(text_.substr(pos_, at - pos_));
  pos_ = at + slot.size();
  first_ = true;
}

void StreamedJson::Element(const nlohmann::ordered_json& e) {
  out_.Write(std::string(first_ ? "[\n    " : ",\n    ") + Indented(e.dump(2), 4));
  first_ = false;
}

void StreamedJson::EndArray() { out_.Write(first_ ? "[]" : "\n  ]"); }

void StreamedJson::Value(const nlohmann::ordered_json& v) { out_.Write(Indented(v.dump(2), 2)); }

void StreamedJson::Finish() {
  out_.Write(text_.substr(pos_) + "\n");
  out_.Close();
}

}  // namespace dobtc::api_internal
