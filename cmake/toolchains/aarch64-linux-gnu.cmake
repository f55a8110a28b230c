# Cross build for aarch64 Linux with Debian's g++-aarch64-linux-gnu; tests run under qemu-user.
# FCL/ccd for arm64 come from a sysroot made by scripts/install-cross-aarch64.sh (GNEP_ARM64_SYSROOT,
# default <source>/build/sysroot-arm64); header-only Eigen, Catch2, nlohmann and CLI11 from /usr.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
get_filename_component(_gnep_root "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
set(GNEP_ARM64_SYSROOT "${_gnep_root}/build/sysroot-arm64" CACHE PATH "arm64 libraries unpacked from Debian packages")
set(CMAKE_FIND_ROOT_PATH "${GNEP_ARM64_SYSROOT}" /usr/aarch64-linux-gnu /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${GNEP_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-Wl,-rpath-link,${GNEP_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu")
# Dynamically linked programs that start a thread hang under qemu-user 7.2 (../shared/NOTES.md):
# the emulated tests are linked statically.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
