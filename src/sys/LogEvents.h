#pragma once
// PetscLog events (-log_view): a class of events registered in one call, and an event
// open for one scope.
#include <initializer_list>
#include <petsclog.h>
#include <utility>

namespace sys {

// Registers the class and its events (collective, like any PetscLogEventRegister; after
// PetscInitialize).
inline PetscErrorCode registerEvents(const char *className,
                                     std::initializer_list<std::pair<const char *, PetscLogEvent *>> events) {
  PetscClassId id;
  PetscFunctionBeginUser;
  PetscCall(PetscClassIdRegister(className, &id));
  for (const auto &e : events) PetscCall(PetscLogEventRegister(e.first, id, e.second));
  PetscFunctionReturn(0);
}

// An event open for one scope.
class EventScope {
public:
  explicit EventScope(PetscLogEvent e) : e_(e) { PetscLogEventBegin(e_, 0, 0, 0, 0); }
  ~EventScope() { PetscLogEventEnd(e_, 0, 0, 0, 0); }
  EventScope(const EventScope &) = delete;
  EventScope &operator=(const EventScope &) = delete;

private:
  PetscLogEvent e_;
};

} // namespace sys
