# Cross build for aarch64-linux-gnu (Debian arm64) with Debian's cross compiler
# (g++-aarch64-linux-gnu) and the target's libraries from Debian multiarch
# (dpkg --add-architecture arm64; apt-get install libpng-dev:arm64 ...;
# scripts/cross-test.sh installs them). Tests run under qemu-user.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Headers and libraries come from the host's / (multiarch puts the target's
# under /usr/lib/aarch64-linux-gnu, the cross compiler's own under /usr/aarch64-linux-gnu);
# programs (pkg-config, the compilers) from the host only.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# pkg-config (libgpiod) must read the target's .pc files, not the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# ctest runs the target's programs under qemu-user with the multiarch root
# (-L /): the dynamic loader /lib/ld-linux-*.so from libc6:<arch>, the same
# build as the libc.so.6 the multiarch libraries bring. Not -L /usr/aarch64-linux-gnu:
# that loader is libc6-<arch>-cross's (2.36-8cross1 in Debian 12), yet the
# search still finds /lib/aarch64-linux-gnu/libc.so.6 (2.36-9+deb12uN), and the
# two disagree on the loader's private data: the first pthread_create loops
# for ever on aarch64 (scanshade-fw --overlap on hung) and crashes on armhf.
find_program(SCANSHADE_QEMU NAMES qemu-aarch64-static qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${SCANSHADE_QEMU} -L /)
