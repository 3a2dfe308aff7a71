#pragma once
// The per-particle fields of dem::Particles, each declared once with its name, width
// and traffic, so resizing, moving, packing and unpacking are one generic loop over
// them. DEM declares its own (Particles.cpp); an owner above (couple's frozen
// coupling payload) adds fields that it alone reads, and they travel with the
// particle like DEM's.
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace dem {

class Particles;

// Where a field's values go, as bits.
enum FieldTraffic : unsigned {
  GhostSlots = 1,   // has entries for ghosts too (else local only)
  GhostRebuild = 2, // sent to ghosts when the halo is rebuilt
  GhostStep = 4,    // refreshed on ghosts every step
  Migrate = 8,      // travels with the particle to a new owner
  Restart = 16,     // kept in a checkpoint record
  Ghost = GhostSlots | GhostRebuild,
  Carried = Migrate | Restart,
};

struct FieldSpec {
  std::string name;
  int width = 1;         // values of the field's type per particle
  unsigned traffic = 0;  // FieldTraffic bits
};

// One field's storage seen as bytes: width values of elemBytes each per particle.
class FieldColumn {
public:
  FieldColumn(FieldSpec spec, size_t elemBytes) : spec_(std::move(spec)), elem_(elemBytes) {}
  virtual ~FieldColumn() = default;
  virtual void resize(Particles &P, size_t n) = 0; // n particles
  virtual char *bytes(Particles &P) = 0;           // particle 0's first value
  virtual std::unique_ptr<FieldColumn> clone() const = 0;
  const FieldSpec &spec() const { return spec_; }
  bool has(unsigned traffic) const { return (spec_.traffic & traffic) != 0; }
  size_t recordBytes() const { return elem_ * (size_t)spec_.width; }
  size_t elemBytes() const { return elem_; }
  void setWidth(int w) { spec_.width = w; }

private:
  FieldSpec spec_;
  size_t elem_;
};

// A field stored in a member of Particles (DEM's own: P.x, P.r, ...).
template <class T> class MemberColumn final : public FieldColumn {
public:
  MemberColumn(FieldSpec s, std::vector<T> Particles::*m) : FieldColumn(std::move(s), sizeof(T)), m_(m) {}
  void resize(Particles &P, size_t n) override { (P.*m_).resize(n * spec().width); }
  char *bytes(Particles &P) override { return reinterpret_cast<char *>((P.*m_).data()); }
  std::unique_ptr<FieldColumn> clone() const override { return std::make_unique<MemberColumn>(*this); }

private:
  std::vector<T> Particles::*m_;
};

// A field an owner added; the column keeps the values.
template <class T> class OwnedColumn final : public FieldColumn {
public:
  explicit OwnedColumn(FieldSpec s) : FieldColumn(std::move(s), sizeof(T)) {}
  void resize(Particles &, size_t n) override { values.resize(n * spec().width); }
  char *bytes(Particles &) override { return reinterpret_cast<char *>(values.data()); }
  std::unique_ptr<FieldColumn> clone() const override { return std::make_unique<OwnedColumn>(*this); }
  std::vector<T> values;
};

// The columns of one Particles, copied deeply with it.
class ColumnSet {
public:
  ColumnSet() = default;
  ColumnSet(const ColumnSet &o) { *this = o; }
  ColumnSet(ColumnSet &&) = default;
  ColumnSet &operator=(ColumnSet &&) = default;
  ColumnSet &operator=(const ColumnSet &o) {
    if (this == &o) return *this;
    cols.clear();
    for (const auto &c : o.cols) cols.push_back(c->clone());
    return *this;
  }
  std::vector<std::unique_ptr<FieldColumn>> cols;
};

} // namespace dem
