#include "app/DemOptions.h"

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
