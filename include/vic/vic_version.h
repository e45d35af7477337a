/* vic_version.h - the single source of vic's version (the build parses these three lines). */
#ifndef VIC_VERSION_H
#define VIC_VERSION_H

#define VIC_VERSION_MAJOR 0
#define VIC_VERSION_MINOR 1
#define VIC_VERSION_PATCH 0

/* ABI major: the SONAME is libvic.so.VIC_VERSION_MAJOR. */
#define VIC_VERSION_NUMBER (VIC_VERSION_MAJOR * 10000 + VIC_VERSION_MINOR * 100 + VIC_VERSION_PATCH)

#endif /* VIC_VERSION_H */
