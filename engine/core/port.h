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

// Removes the last element that matches (a port links to a peer at most once). From the back,
// because a graph unlinks in the reverse order it linked: then each removal is O(1), and tearing
// down a port with 100,000 links is linear, not quadratic.
template <class V, class Pred>
void eraseLastMatch(V& v, Pred match) {
  for (auto it = v.end(); it != v.begin();) {
    --it;
    if (match(*it)) {
      v.erase(it);
      return;
    }
  }
}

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
  // What an out-port's values are, for a file made from them to record and a later reader to
  // check (a BF file's "state": "HumanoidDoF joint angles, 3-DoF, state_convention ..."). Set
  // by the owner when its parameters fix it; empty: not said.
  const std::string& meaning() const { return meaning_; }
  void setMeaning(std::string m) { meaning_ = std::move(m); }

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
  std::string meaning_;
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
  // The linked out-port's meaning(); empty when unlinked or not said.
  std::string sourceMeaning() const { return source_ ? source_->meaning() : std::string(); }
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
    eraseLastMatch(sources_, [&](const OutPort<T>* q) { return q == &peer; });
  }

 private:
  std::vector<const OutPort<T>*> sources_;
};

// Names a slot's handler at compile time, so that the call from a signal inlines it:
//   Slot<StepInfo> step{this, "step", handler<&Learner::onStep>, "..."};
template <auto F>
struct Handler {};
template <auto F>
inline constexpr Handler<F> handler{};

template <class F>
struct HandlerClass;
template <class M, class... A>
struct HandlerClass<void (M::*)(A...)> {
  using type = M;
};

class SlotBase : public PortBase {
 public:
  using PortBase::PortBase;
  // Type-erased on the payload so that a trigger slot can take any signal.
  using Invoke = void (*)(SlotBase*, const void*);
  void invoke(const void* payload) { invoke_(this, payload); }
  Invoke invoker() const { return invoke_; }

 protected:
  Invoke invoke_ = nullptr;
};

template <class P>
class Slot final : public SlotBase {
 public:
  // The handler is void M::f(const P&).
  template <auto F>
  Slot(Module* owner, std::string name, Handler<F>, std::string help)
      : SlotBase(owner, PortKind::EventIn, typeOf<P>(), std::move(name), std::move(help),
                 kUnlimitedLinks, false) {
    using M = typename HandlerClass<decltype(F)>::type;
    invoke_ = [](SlotBase* s, const void* p) {
      (static_cast<M&>(s->owner()).*F)(*static_cast<const P*>(p));
    };
  }
};

template <>
class Slot<Trigger> final : public SlotBase {
 public:
  // The handler is void M::f(): a trigger ignores the payload of whatever signal reaches it.
  template <auto F>
  Slot(Module* owner, std::string name, Handler<F>, std::string help)
      : SlotBase(owner, PortKind::EventIn, typeOf<Trigger>(), std::move(name), std::move(help),
                 kUnlimitedLinks, false) {
    using M = typename HandlerClass<decltype(F)>::type;
    invoke_ = [](SlotBase* s, const void*) { (static_cast<M&>(s->owner()).*F)(); };
  }
};

class SignalBase : public PortBase {
 public:
  using PortBase::PortBase;

 protected:
  void onLink(PortBase& peer) override {
    auto* slot = static_cast<SlotBase*>(&peer);
    targets_.push_back({slot->invoker(), slot});
  }
  void onUnlink(PortBase& peer) override {
    eraseLastMatch(targets_, [&](const Target& t) { return t.slot == &peer; });
  }
  void emitErased(const void* payload) const {
    // The single-link case, the common one, skips the loop's bounds loads.
    if (targets_.size() == 1) {
      const Target& t = targets_.front();
      t.invoke(t.slot, payload);
      return;
    }
    for (const Target& t : targets_) t.invoke(t.slot, payload);
  }

 private:
  struct Target {
    SlotBase::Invoke invoke;
    SlotBase* slot;
  };
  std::vector<Target> targets_;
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
