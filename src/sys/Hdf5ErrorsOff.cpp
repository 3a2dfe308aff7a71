#include "sys/Hdf5ErrorsOff.h"
#include <hdf5.h>

namespace sys {

Hdf5ErrorsOff::Hdf5ErrorsOff() {
  H5E_auto2_t f = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &f, &data_);
  func_ = reinterpret_cast<void (*)()>(f);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  off_ = true;
}

void Hdf5ErrorsOff::restore() {
  if (!off_) return;
  H5Eset_auto2(H5E_DEFAULT, reinterpret_cast<H5E_auto2_t>(func_), data_);
  off_ = false;
}

} // namespace sys
