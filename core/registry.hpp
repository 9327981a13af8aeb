// A name -> factory table. Built-ins are added explicitly (static registrars would be
// dead-stripped from libraries); plugins add theirs through the plugin entry point.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace omnitraj {

class UnknownNameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class Product, class... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Product>(Args...)>;
  struct Entry {
    std::string name;
    std::string description;
    Factory factory;
  };

  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  // Throws when the name is taken: a plugin must not silently replace a built-in. A name this
  // build left out may be added (by a plugin), and then it is no longer left out.
  void add(const std::string& name, Factory factory, std::string description) {
    if (entries_.count(name))
      throw std::runtime_error(kind_ + " '" + name + "' is already registered");
    entries_[name] = Entry{name, std::move(description), std::move(factory)};
    left_out_.erase(name);
  }

  // A built-in name that this build does not have (its library was not built in), with what
  // it takes to have it. It stays unregistered; asking for it says so instead of "unknown".
  // Throws, like add, when the name is registered or already left out.
  void add_left_out(const std::string& name, std::string what_it_takes) {
    if (entries_.count(name))
      throw std::runtime_error(kind_ + " '" + name + "' is registered, it cannot be left out");
    if (!left_out_.emplace(name, std::move(what_it_takes)).second)
      throw std::runtime_error(kind_ + " '" + name + "' is already left out");
  }

  bool contains(const std::string& name) const { return entries_.count(name) != 0; }

  std::unique_ptr<Product> create(const std::string& name, Args... args) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) throw UnknownNameError(unknown(name));
    return it->second.factory(std::forward<Args>(args)...);
  }

  // The error for a name that is not registered: "unknown <kind> 'x' (known: ...)", or for a
  // name this build left out, that it is not built in and what it takes.
  std::string unknown(const std::string& name) const {
    auto it = left_out_.find(name);
    if (it != left_out_.end())
      return kind_ + " '" + name + "' is not built in: " + it->second;
    return "unknown " + kind_ + " '" + name + "' (known: " + known() + ")";
  }

  // Entries sorted by name.
  std::vector<Entry> entries() const {
    std::vector<Entry> out;
    for (const auto& kv : entries_) out.push_back(kv.second);
    return out;
  }

  // The registered names, then those left out with what they take, grouped ("a, b; not built
  // in: c, d (what c and d take)"): the messages that say "known: ..." show both.
  std::string known() const {
    std::string s;
    for (const auto& kv : entries_) s += (s.empty() ? "" : ", ") + kv.first;
    std::map<std::string, std::string> names_by_need;
    for (const auto& kv : left_out_) {
      std::string& names = names_by_need[kv.second];
      names += (names.empty() ? "" : ", ") + kv.first;
    }
    std::string missing;
    for (const auto& kv : names_by_need)
      missing += (missing.empty() ? "" : "; ") + kv.second + " (" + kv.first + ")";
    if (!missing.empty()) s += (s.empty() ? "" : "; ") + std::string("not built in: ") + missing;
    return s;
  }

  // Left-out names and what each takes, sorted by name.
  const std::map<std::string, std::string>& left_out() const { return left_out_; }

  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::map<std::string, Entry> entries_;
  // Last: the members before it keep their offsets, on which inline code compiled into
  // plugins relies.
  std::map<std::string, std::string> left_out_;
};

}  // namespace omnitraj
