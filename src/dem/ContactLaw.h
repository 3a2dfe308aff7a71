#pragma once
// The contact force between two spheres (or a sphere and a wall), from the model's
// stiffness and damping (src/dem/contacts/: Hertz-Mindlin, linear spring-dashpot) and
// what every model shares:
//   F_n = k_n d - g_n v_n
//   tangential: s += v_t dt (s kept in the tangent plane), F_t = -k_t s - g_t v_t,
//            |F_t| <= mu F_n, with s reset to the sliding value when it slips.
// Sign convention: n points from a to b, d > 0 is the overlap, the returned
// force acts on b (the force on a is its negative).
#include "dem/Params.h"
#include "dem/Vec3.h"
#include "dem/contacts/HertzMindlin.h"
#include "dem/contacts/LinearSpringDashpot.h"
#include <cmath>
#include <memory>
#include <vector>

namespace dem {

// One contact of a model. sm = sqrt(m*). vrel: velocity of b's contact point relative
// to a's. shear: history. Returns the force on b.
template <class Model>
inline V3 contactForce(const Model &model, double mu, V3 n, double delta, double Rstar, double sm, V3 vrel,
                       V3 &shear, double dt) {
  const ContactCoefficients k = model.at(delta, Rstar, sm);
  const double vn = dot(vrel, n);
  const V3 vt = vrel - vn * n;
  const double Fn = k.kn * delta - k.gn * vn;
  // Keep the spring in the current tangent plane, magnitude preserved.
  const double p = dot(shear, n);
  if (p != 0) {
    shear -= p * n;
    const double t2 = norm2(shear);
    if (t2 > 0) {
      const double x = p * p / t2; // small: the contact normal turns little per step
      shear *= x < 1e-6 ? 1 + x * (0.5 - 0.125 * x) : std::sqrt(1 + x);
    }
  }
  shear += dt * vt;
  V3 Ft = -k.kt * shear - k.gt * vt;
  const double ft2 = norm2(Ft);
  const double lim = mu * (Fn > 0 ? Fn : 0.0);
  if (ft2 > lim * lim) {
    if (ft2 > 0) {
      Ft *= lim / std::sqrt(ft2);
      shear = (-1.0 / k.kt) * (Ft + k.gt * vt);
    }
  }
  return Fn * n + Ft;
}

class ContactList;
struct MinImage;
class Particles;

// One contact model with the friction, chosen by name (ContactParams::model): what the
// pair list and the walls call. history: the model's historyDoubles() values.
class ContactLaw {
public:
  virtual ~ContactLaw() = default;
  virtual V3 force(V3 n, double delta, double Rstar, double sm, V3 vrel, double *history, double dt) const = 0;
  // Every pair force of the step (ContactList::compute with the model inlined).
  virtual void computePairs(ContactList &pairs, const Particles &P, const MinImage &mi, double dt) const = 0;
  virtual double criticalStep(double m, double r) const = 0;
  virtual int historyDoubles() const = 0;
};

// A model's force with the friction, by value in the pair loop.
template <class Model> struct ModelForce {
  Model model;
  double mu;
  V3 force(V3 n, double delta, double Rstar, double sm, V3 vrel, V3 &shear, double dt) const {
    return contactForce(model, mu, n, delta, Rstar, sm, vrel, shear, dt);
  }
};

// The model registered as c.model; std::invalid_argument for an unknown name or
// parameters the model refuses.
std::unique_ptr<ContactLaw> makeContactLaw(const ContactParams &c);

struct ContactModelInfo {
  const char *name, *help;
};
// The registered models, in registration order (the first is the default).
std::vector<ContactModelInfo> contactModels();

} // namespace dem
