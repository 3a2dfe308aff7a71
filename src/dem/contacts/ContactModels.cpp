// The contact model registry: each model class (contacts/ContactModel.h) once, by name.
#include "dem/contacts/ContactStyle.h"
#include "dem/contacts/HertzMindlin.h"
#include "dem/contacts/LinearSpringDashpot.h"
#include <stdexcept>
#include <string>

namespace dem {

namespace {
struct Entry {
  ContactModelInfo info;
  std::unique_ptr<ContactLaw> (*make)(const ContactParams &);
};

template <class Model> Entry style() {
  return {{Model::kName, Model::kHelp},
          [](const ContactParams &c) -> std::unique_ptr<ContactLaw> { return std::make_unique<ContactLawOf<Model>>(c); }};
}

const std::vector<Entry> &registry() {
  static const std::vector<Entry> all = {
      style<HertzMindlin>(),
      style<LinearSpringDashpot>(),
  };
  return all;
}
} // namespace

std::unique_ptr<ContactLaw> makeContactLaw(const ContactParams &c) {
  std::string known;
  for (const Entry &e : registry()) {
    if (c.model != e.info.name) {
      known += (known.empty() ? "" : ", ") + std::string(e.info.name);
      continue;
    }
    auto law = e.make(c);
    if (!(c.restitution > 0 && c.restitution <= 1))
      throw std::invalid_argument("DEM: restitution coefficient must lie in (0, 1]");
    return law;
  }
  throw std::invalid_argument("DEM: unknown contact model '" + c.model + "' (known: " + known + ")");
}

std::vector<ContactModelInfo> contactModels() {
  std::vector<ContactModelInfo> out;
  for (const Entry &e : registry()) out.push_back(e.info);
  return out;
}

} // namespace dem
