/**
 * @file ldpmp.h
 * @brief ldpmp: Lattice Discrete Particle Model for particle-filled
 *        thermosetting polymers (LDPM-P). Includes every public header.
 */
#ifndef LDPMP_H
#define LDPMP_H

#include "ldpmp/core.h"
#include "ldpmp/csv.h"
#include "ldpmp/input.h"
#include "ldpmp/mesh.h"
#if __has_include("ldpmp/material.h")
#include "ldpmp/material.h"
#endif
#if __has_include("ldpmp/geometry.h")
#include "ldpmp/geometry.h"
#endif
#if __has_include("ldpmp/vtk.h")
#include "ldpmp/vtk.h"
#endif
#if __has_include("ldpmp/lattice.h")
#include "ldpmp/lattice.h"
#endif
#if __has_include("ldpmp/solver.h")
#include "ldpmp/solver.h"
#endif

#endif /* LDPMP_H */
