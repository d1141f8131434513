# Cross build for arm-linux-gnueabihf (Debian armhf) with Debian's cross compiler
# (g++-arm-linux-gnueabihf) and the target's libraries from Debian multiarch
# (dpkg --add-architecture armhf; apt-get install libpng-dev:armhf ...;
# scripts/cross-test.sh installs them). Tests run under qemu-user.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)

set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)

# Headers and libraries come from the host's / (multiarch puts the target's
# under /usr/lib/arm-linux-gnueabihf, the cross compiler's own under /usr/arm-linux-gnueabihf);
# programs (pkg-config, the compilers) from the host only.
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# pkg-config (libgpiod) must read the target's .pc files, not the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# ctest runs the target's programs under qemu-user with the multiarch root
# (-L /): the dynamic loader /lib/ld-linux-*.so from libc6:<arch>, the same
# build as the libc.so.6 the multiarch libraries bring. Not -L /usr/arm-linux-gnueabihf:
# that loader is libc6-<arch>-cross's (2.36-8cross1 in Debian 12), yet the
# search still finds /lib/arm-linux-gnueabihf/libc.so.6 (2.36-9+deb12uN), and the
# two disagree on the loader's private data: the first pthread_create loops
# for ever on aarch64 (scanshade-fw --overlap on hung) and crashes on armhf.
find_program(SCANSHADE_QEMU NAMES qemu-arm-static qemu-arm REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${SCANSHADE_QEMU} -L /)
