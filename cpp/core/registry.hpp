#pragma once
// A model category chosen by name (style: physics is chosen by the case, not by if-chains).
// Each category (drag law, prescribed flow, contact law, integrator, coalescence criterion ...)
// keeps one Registry of name -> value, where the value is whatever the category builds from
// (an enum, a factory function). The case schema takes its allowed choices from names(), so a
// choice the code cannot build cannot be written in a case, and a name the schema admits is
// always found here. An entry named "none" is the category's "switched off".
//   static const Registry<DragFactory> r("drag law", {{"gidaspow", make_gidaspow}, ...});
//   const DragFactory& make = r.at(name);   // InputError naming the category and the choices
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace afloc {

template <class Value>
class Registry {
 public:
  using Entry = std::pair<std::string, Value>;

  /// category: what the names choose, for messages ("drag law"). Names are matched exactly
  /// (the schema has already mapped the case's spelling to the declared one); a name given
  /// twice is a bug (std::logic_error).
  Registry(std::string category, std::initializer_list<Entry> entries) : category_(std::move(category)) {
    for (const Entry& e : entries) {
      if (find(e.first) != nullptr) throw std::logic_error("Registry " + category_ + ": '" + e.first + "' twice");
      entries_.push_back(e);
    }
  }

  /// Every name, in registration order (the schema's choices; the first is not the default).
  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> n;
    n.reserve(entries_.size());
    for (const Entry& e : entries_) n.push_back(e.first);
    return n;
  }
  /// The value registered under name, or null.
  [[nodiscard]] const Value* find(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.first == name) return &e.second;
    return nullptr;
  }
  /// The value registered under name; InputError naming the category and the choices if none.
  [[nodiscard]] const Value& at(std::string_view name) const {
    if (const Value* v = find(name)) return *v;
    std::string list;
    for (const Entry& e : entries_) list += (list.empty() ? "'" : ", '") + e.first + "'";
    throw InputError("unknown " + category_ + " '" + std::string(name) + "' (one of " + list + ")");
  }
  /// The name registered for value (for enum-valued registries), or "" if none.
  [[nodiscard]] std::string name_of(const Value& v) const {
    for (const Entry& e : entries_)
      if (e.second == v) return e.first;
    return {};
  }
  [[nodiscard]] const std::string& category() const { return category_; }
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::string category_;
  std::vector<Entry> entries_;
};

}  // namespace afloc
