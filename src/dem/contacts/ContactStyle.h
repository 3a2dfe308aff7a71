#pragma once
// ContactLaw for one model class (contacts/ContactModel.h): the pair loop of
// ContactList with the model's force inlined.
#include "dem/ContactLaw.h"
#include "dem/ContactList.h"

namespace dem {

template <class Model> class ContactLawOf final : public ContactLaw {
public:
  explicit ContactLawOf(const ContactParams &c) : f_{Model(c), c.friction} {}
  V3 force(V3 n, double delta, double Rstar, double sm, V3 vrel, double *history, double dt) const override {
    return f_.force(n, delta, Rstar, sm, vrel, *reinterpret_cast<V3 *>(history), dt);
  }
  void computePairs(ContactList &pairs, const Particles &P, const MinImage &mi, double dt) const override {
    pairs.compute(P, mi, f_, dt);
  }
  double criticalStep(double m, double r) const override { return f_.model.criticalStep(m, r); }
  int historyDoubles() const override { return Model::kHistoryDoubles; }
  static_assert(Model::kHistoryDoubles == kTangentialSpringDoubles, "contactForce keeps the tangential spring");

private:
  ModelForce<Model> f_;
};

} // namespace dem
