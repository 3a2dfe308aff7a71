# The lowest layer, below mesh, no physics: the heap and PETSc's allocator in huge pages
# (LargePages), the byte packing of MPI messages and checkpoint records (ByteCodec.h),
# HDF5's error printing turned off for a scope (Hdf5ErrorsOff), and the one file that
# includes a private PETSc header (PetscShims), and PetscError (a PETSc error code as an
# exception at a module boundary). It includes no other module's headers.
add_library(fibreperm_sys LargePages.cpp Hdf5ErrorsOff.cpp PetscShims.cpp PetscError.cpp)
target_link_libraries(fibreperm_sys PUBLIC fibreperm_deps)
