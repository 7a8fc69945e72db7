# Cross-compiling nlbtc for 64-bit ARM Linux with Debian's cross toolchain:
#
#   scripts/install-deps.sh --cross-aarch64     # g++-aarch64-linux-gnu, the arm64 -dev packages, qemu-user
#   cmake -S . -B build-aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DNLBTC_BUILD_BENCH=OFF
#   cmake --build build-aarch64 -j2 && ctest --test-dir build-aarch64 -j2   # runs under qemu-aarch64
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Libraries and CMake packages of the target (Debian multiarch: the arm64
# -dev packages install into /usr/lib/aarch64-linux-gnu); programs (flex,
# bison) of the host. Header-only packages (Eigen, CLI11) are
# architecture-independent and found in /usr as usual.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# ctest (and gtest_discover_tests) run the test programs through qemu; -L
# points it at the target's dynamic loader and libraries.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)

# pkg-config (libedit, for the interactive prompt) must read the target's .pc
# files, not the host's.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "")
