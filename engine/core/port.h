// Ports, declared as members of a module.
//   Data (pull):  OutPort<T> exposes a value; InPort<T>::get() reads the linked one by const reference.
//   Events (push): Signal<P>::emit(p) calls every linked Slot<P>'s handler with p.
// A link resolves into a pointer or a function pointer when it is made, so a pull or an emit costs
// no lookup, map or allocation.
#pragma once

#include <string>
#include <vector>

#include "engine/core/types.h"

namespace skygraph {

class Module;

enum class PortKind { DataOut, DataIn, EventOut, EventIn };
const char* portKindName(PortKind k);  // "out", "in", "signal", "slot"

constexpr int kUnlimitedLinks = -1;

struct PortSpec {
  std::string name;
  PortKind kind = PortKind::DataOut;
  TypeId type = nullptr;
  std::string help;
  int max_links = kUnlimitedLinks;
  bool required = false;  // an in-port that must be linked before the graph can run
};

class PortBase {
 public:
  PortBase(Module* owner, PortKind kind, TypeId type, std::string name, std::string help,
           int max_links, bool required);
  virtual ~PortBase() = default;
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;

  Module& owner() const { return *owner_; }
  const PortSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  PortKind kind() const { return spec_.kind; }
  TypeId type() const { return spec_.type; }
  const std::vector<PortBase*>& peers() const { return peers_; }
  std::string label() const;  // "node.port"

  // Only Graph links ports, after checkLink() accepted the pair.
  static void link(PortBase& from, PortBase& to);
  static void unlink(PortBase& from, PortBase& to);

 protected:
  virtual void onLink(PortBase&) {}
  virtual void onUnlink(PortBase&) {}
  Module* owner_;

 private:
  PortSpec spec_;
  std::vector<PortBase*> peers_;
};

[[noreturn]] void throwUnlinkedInPort(const PortBase& port);

template <class T>
class OutPort final : public PortBase {
 public:
  // Pull reads *value: the cheapest port.
  OutPort(Module* owner, std::string name, const T* value, std::string help)
      : PortBase(owner, PortKind::DataOut, typeOf<T>(), std::move(name), std::move(help),
                 kUnlimitedLinks, false),
        value_(value) {}
  // Pull calls owner->getter(): for values computed on demand.
  template <class M>
  OutPort(M* owner, std::string name, const T& (M::*getter)(), std::string help)
      : PortBase(owner, PortKind::DataOut, typeOf<T>(), std::move(name), std::move(help),
                 kUnlimitedLinks, false),
        getter_(static_cast<Getter>(getter)) {}

  const T& get() const { return value_ ? *value_ : (owner_->*getter_)(); }
  const T* direct() const { return value_; }

 private:
  using Getter = const T& (Module::*)();
  const T* value_ = nullptr;
  Getter getter_ = nullptr;
};

struct InPortOptions {
  bool required = true;
};

template <class T>
class InPort final : public PortBase {
 public:
  InPort(Module* owner, std::string name, std::string help, InPortOptions opt = {})
      : PortBase(owner, PortKind::DataIn, typeOf<T>(), std::move(name), std::move(help), 1,
                 opt.required) {}

  bool linked() const { return source_ != nullptr; }
  const T& get() const {
    if (direct_) return *direct_;
    if (!source_) throwUnlinkedInPort(*this);
    return source_->get();
  }

 protected:
  void onLink(PortBase& peer) override {
    source_ = static_cast<OutPort<T>*>(&peer);
    direct_ = source_->direct();
  }
  void onUnlink(PortBase&) override {
    source_ = nullptr;
    direct_ = nullptr;
  }

 private:
  const OutPort<T>* source_ = nullptr;
  const T* direct_ = nullptr;
};

// An in-port that takes any number of links, read by index (e.g. several rewards to sum).
template <class T>
class MultiInPort final : public PortBase {
 public:
  MultiInPort(Module* owner, std::string name, std::string help, InPortOptions opt = {})
      : PortBase(owner, PortKind::DataIn, typeOf<T>(), std::move(name), std::move(help),
                 kUnlimitedLinks, opt.required) {}

  size_t size() const { return sources_.size(); }
  const T& get(size_t i) const { return sources_[i]->get(); }

 protected:
  void onLink(PortBase& peer) override { sources_.push_back(static_cast<OutPort<T>*>(&peer)); }
  void onUnlink(PortBase& peer) override {
    std::erase(sources_, static_cast<OutPort<T>*>(&peer));
  }

 private:
  std::vector<const OutPort<T>*> sources_;
};

class SlotBase : public PortBase {
 public:
  using PortBase::PortBase;
  // Type-erased on the payload so that a trigger slot can take any signal.
  void invoke(const void* payload) { invoke_(this, payload); }

 protected:
  void (*invoke_)(SlotBase*, const void*) = nullptr;
};

template <class P>
class Slot final : public SlotBase {
 public:
  template <class M>
  Slot(M* owner, std::string name, void (M::*handler)(const P&), std::string help)
      : SlotBase(owner, PortKind::EventIn, typeOf<P>(), std::move(name), std::move(help),
                 kUnlimitedLinks, false),
        handler_(static_cast<Handler>(handler)) {
    invoke_ = [](SlotBase* s, const void* p) {
      auto* self = static_cast<Slot*>(s);
      (self->owner_->*(self->handler_))(*static_cast<const P*>(p));
    };
  }

 private:
  using Handler = void (Module::*)(const P&);
  Handler handler_;
};

template <>
class Slot<Trigger> final : public SlotBase {
 public:
  template <class M>
  Slot(M* owner, std::string name, void (M::*handler)(), std::string help)
      : SlotBase(owner, PortKind::EventIn, typeOf<Trigger>(), std::move(name), std::move(help),
                 kUnlimitedLinks, false),
        handler_(static_cast<Handler>(handler)) {
    invoke_ = [](SlotBase* s, const void*) {
      auto* self = static_cast<Slot*>(s);
      (self->owner_->*(self->handler_))();
    };
  }

 private:
  using Handler = void (Module::*)();
  Handler handler_;
};

class SignalBase : public PortBase {
 public:
  using PortBase::PortBase;

 protected:
  void onLink(PortBase& peer) override { targets_.push_back(static_cast<SlotBase*>(&peer)); }
  void onUnlink(PortBase& peer) override { std::erase(targets_, static_cast<SlotBase*>(&peer)); }
  void emitErased(const void* payload) const {
    for (SlotBase* t : targets_) t->invoke(payload);
  }

 private:
  std::vector<SlotBase*> targets_;
};

template <class P>
class Signal final : public SignalBase {
 public:
  Signal(Module* owner, std::string name, std::string help)
      : SignalBase(owner, PortKind::EventOut, typeOf<P>(), std::move(name), std::move(help),
                   kUnlimitedLinks, false) {}
  void emit(const P& payload) const { emitErased(&payload); }
};

template <>
class Signal<Trigger> final : public SignalBase {
 public:
  Signal(Module* owner, std::string name, std::string help)
      : SignalBase(owner, PortKind::EventOut, typeOf<Trigger>(), std::move(name), std::move(help),
                   kUnlimitedLinks, false) {}
  void emit() const {
    static const Trigger t;
    emitErased(&t);
  }
};

}  // namespace skygraph
