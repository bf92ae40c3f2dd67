/* version.h -- the code version: git describe of the build (build/version.c, generated
 * by the Makefile). A header of its own, so that dfsph-sweep, which does not link the
 * solver library, prints it too. */
#ifndef DFSPH_VERSION_H
#define DFSPH_VERSION_H

extern const char *const dfsph_version_string;
#define dfsph_version dfsph_version_string

#endif
