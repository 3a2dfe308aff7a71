#include "app/DemOptions.h"
#include "dem/ContactLaw.h"

namespace app {

dem::FibreVolume readFibreVolume(OptionReader &opt) {
  return opt.text("-fibre_volume", "cylinder",
                  "solid (and mass) a sphere stands for: cylinder = the fibre segment around it (diameter d, its "
                  "share of the fibre length), so the fluid sees the bundle's porosity; sphere = the sphere itself",
                  {"cylinder", "sphere"}) == "sphere"
             ? dem::FibreVolume::Sphere
             : dem::FibreVolume::Cylinder;
}

double readFibreLength(OptionReader &opt, double sceneLength, const std::string &what) {
  const double L = opt.real("-fibre_length", 0.0, "m", ("fibre length; 0: " + what).c_str(), 0.0);
  return L > 0 ? L : sceneLength;
}

double readDampingCoefficient(OptionReader &opt) {
  return opt.real("-damping_coefficient", 0.7, "", "local damping alpha (with effect 'damping')", 0.0, 1.0, false);
}

dem::ContactParams readContactParams(OptionReader &opt) {
  const dem::ContactParams def;
  dem::ContactParams c;
  opt.group("Contacts (effect 'contacts')");
  std::vector<std::string> names;
  std::string help = "contact model:";
  for (const dem::ContactModelInfo &m : dem::contactModels()) {
    names.push_back(m.name);
    help += std::string(" ") + m.name + " = " + m.help + ";";
  }
  help.pop_back();
  c.model = opt.text("-contact_model", def.model, help.c_str(), names);
  c.youngsModulus = opt.real("-contact_youngs_modulus", def.youngsModulus, "Pa", "Young's modulus E (hertz_mindlin)",
                             0.0, 1e300, true);
  c.poissonRatio = opt.real("-contact_poisson_ratio", def.poissonRatio, "", "Poisson's ratio nu (hertz_mindlin)", 0.0,
                            0.5, false);
  c.normalStiffness = opt.real("-contact_normal_stiffness", def.normalStiffness, "N/m",
                               "normal spring k_n (linear_spring_dashpot: required)", 0.0);
  c.tangentialStiffness = opt.real("-contact_tangential_stiffness", def.tangentialStiffness, "N/m",
                                   "tangential spring k_t (linear_spring_dashpot); 0: 2/7 k_n", 0.0);
  c.restitution = opt.real("-contact_restitution", def.restitution, "",
                           "coefficient of normal restitution e (sets the damping)", 0.0, 1.0, true);
  c.friction = opt.real("-contact_friction", def.friction, "", "Coulomb friction coefficient mu", 0.0);
  if (!opt.helpOnly() && c.model == "linear_spring_dashpot" && !(c.normalStiffness > 0))
    throw InputError("-contact_model linear_spring_dashpot needs a positive -contact_normal_stiffness (N/m)");
  return c;
}

void FibreSetup::read(OptionReader &opt, double defaultLength, const std::string &lengthWhat) {
  opt.group("Fibres");
  fibre.diameter = opt.real("-fibre_diameter", 80e-6, "m", "fibre (sphere) diameter d", 0.0, 1e300, true);
  fibre.length = readFibreLength(opt, defaultLength, lengthWhat);
  fibre.density = opt.real("-fibre_density", 1500.0, "kg/m^3",
                           "fibre material density (mass scaling up to 1e12 accepted; below 1e-3 the masses lose precision)",
                           1e-3, 1e12);
  fibre.spacingRatio = opt.real("-fibre_sphere_spacing", 1.0, "",
                                "largest sphere centre distance over d (the chain covers the fibre exactly)", 0.5, 2.0);
  fibre.volume = readFibreVolume(opt);
  opt.group("Parallel bonds");
  bond.normalStiffness = opt.real("-bond_normal_stiffness", 1.85e11, "Pa/m", "normal stiffness per area k_bn", 0.0, 1e300, true);
  bond.shearStiffness = opt.real("-bond_shear_stiffness", 5.0e11, "Pa/m", "shear stiffness per area k_bs", 0.0, 1e300, true);
  bond.radiusRatio = opt.real("-bond_radius_ratio", 1.0, "", "lambda, bond radius over particle radius", 0.0, 1.0, true);
  bond.tensileStrength = opt.real("-bond_tensile_strength", 3e5, "Pa", "peak tensile stress at the bond edge", 0.0, 1e300, true);
  bond.shearStrength = opt.real("-bond_shear_strength", 3e5, "Pa", "peak shear stress at the bond edge", 0.0, 1e300, true);
  opt.group("DEM time step");
  dt = opt.real("-dem_dt", 0.0, "s", "DEM step; 0: dem_dt_safety x the critical step (larger than critical is refused)", 0.0);
  dtSafety = opt.real("-dem_dt_safety", 0.2, "", "fraction of the critical step used when -dem_dt is not given", 0.0, 1.0, true);
}

void FibreSetup::applyEffects(const EffectSet &fx) {
  if (!fx.has("breakage")) bond.tensileStrength = bond.shearStrength = 1e300;
}

} // namespace app
