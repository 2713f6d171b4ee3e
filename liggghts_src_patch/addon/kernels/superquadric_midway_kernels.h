// Stateless contact kernels for superquadric particles after Wang & Ji (2019), Acta Phys. Sin. 68:234501,
// section 2. Header-only C++17, no LIGGGHTS includes; see doc/kernels.md. One header per concern:
//   superquadric_midway_algebra.h   vectors, 3x3 matrices, small LU factors
//   superquadric_midway_shape.h     shapes, poses (with the ellipsoid's world quadric), the gauge
//   superquadric_midway_surface.h   support points, ray distance, mean curvature, capped radii
//   superquadric_midway_contact.h   solver settings and counters, the warm start, the contact result
//   superquadric_midway_prescreen.h support-function and bounding-box pre-screens
//   superquadric_midway_solver.h    midway-point Newton (eqs. 2-3) and its fallbacks, overlap and R*
//   superquadric_midway_gradient.h  the energy-consistent gradient of delta + w R* (one adjoint solve)
//   superquadric_midway_walls.h     planes, the inside of a cylinder, mesh face velocities
//   superquadric_midway_wall_gradient.h  the energy-consistent gradient of a wall contact
//   superquadric_midway_mesh_patches.h   one contact per flat patch of a triangle mesh
//   superquadric_midway_hertz.h     Hertz force with damping (eqs. 4-5)
#ifndef SUPERQUADRIC_MIDWAY_KERNELS_H
#define SUPERQUADRIC_MIDWAY_KERNELS_H

#include "superquadric_midway_algebra.h"
#include "superquadric_midway_shape.h"
#include "superquadric_midway_surface.h"
#include "superquadric_midway_contact.h"
#include "superquadric_midway_prescreen.h"
#include "superquadric_midway_solver.h"
#include "superquadric_midway_gradient.h"
#include "superquadric_midway_walls.h"
#include "superquadric_midway_wall_gradient.h"
#include "superquadric_midway_mesh_patches.h"
#include "superquadric_midway_triangle.h"
#include "superquadric_midway_hertz.h"

#endif  // SUPERQUADRIC_MIDWAY_KERNELS_H
