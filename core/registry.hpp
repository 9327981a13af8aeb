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

  // Throws when the name is taken: a plugin must not silently replace a built-in.
  void add(const std::string& name, Factory factory, std::string description) {
    if (entries_.count(name))
      throw std::runtime_error(kind_ + " '" + name + "' is already registered");
    entries_[name] = Entry{name, std::move(description), std::move(factory)};
  }

  bool contains(const std::string& name) const { return entries_.count(name) != 0; }

  std::unique_ptr<Product> create(const std::string& name, Args... args) const {
    auto it = entries_.find(name);
    if (it == entries_.end())
      throw UnknownNameError("unknown " + kind_ + " '" + name + "' (known: " + known() + ")");
    return it->second.factory(std::forward<Args>(args)...);
  }

  // Entries sorted by name.
  std::vector<Entry> entries() const {
    std::vector<Entry> out;
    for (const auto& kv : entries_) out.push_back(kv.second);
    return out;
  }

  std::string known() const {
    std::string s;
    for (const auto& kv : entries_) s += (s.empty() ? "" : ", ") + kv.first;
    return s;
  }

  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::map<std::string, Entry> entries_;
};

}  // namespace omnitraj
