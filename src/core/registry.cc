#include "core/registry.h"

#include <stdexcept>

namespace formica {

namespace {
template <typename T>
void AddUnique(std::vector<std::unique_ptr<T>>& v, std::unique_ptr<T> p, const char* what) {
  FORMICA_THROW_UNLESS(p != nullptr, what);
  for (const auto& q : v) {
    if (q->id() == p->id()) throw std::logic_error(std::string(what) + " registered twice: " + p->id());
  }
  v.push_back(std::move(p));
}

template <typename T>
const T* FindById(const std::vector<std::unique_ptr<T>>& v, const std::string& id) {
  for (const auto& p : v) {
    if (p->id() == id) return p.get();
  }
  return nullptr;
}

template <typename T>
std::string Ids(const std::vector<std::unique_ptr<T>>& v) {
  std::string s;
  for (const auto& p : v) s += (s.empty() ? "" : ", ") + p->id();
  return s;
}
}  // namespace

void Registry::Add(std::unique_ptr<Engine> e) { AddUnique(engines_, std::move(e), "engine"); }
void Registry::Add(std::unique_ptr<ControllerPlugin> c) {
  AddUnique(controllers_, std::move(c), "controller");
}
void Registry::Add(std::unique_ptr<LayoutPlugin> l) { AddUnique(layouts_, std::move(l), "layout"); }

const Engine* Registry::FindEngine(const std::string& id) const { return FindById(engines_, id); }
const ControllerPlugin* Registry::FindController(const std::string& id) const {
  return FindById(controllers_, id);
}
const LayoutPlugin* Registry::FindLayout(const std::string& id) const {
  return FindById(layouts_, id);
}
std::string Registry::EngineIds() const { return Ids(engines_); }
std::string Registry::ControllerIds() const { return Ids(controllers_); }
std::string Registry::LayoutIds() const { return Ids(layouts_); }

}  // namespace formica
