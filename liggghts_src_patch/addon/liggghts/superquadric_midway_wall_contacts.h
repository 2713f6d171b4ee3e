/* ----------------------------------------------------------------------
   The wall adapter of `surface superquadric/midway`: primitive planes and
   cylinders (fix wall/gran hands them over, patches/0003 and 0010) and mesh
   triangles (fix wall/gran hands over each triangle within the bounding
   sphere, patches/0011), each contact solved by the engine-free kernels
   (sqmidway::contactWithPlane, sqmidway::contactInsideCylinder,
   sqmidway::contactWithTriangle, superquadric_midway_mesh_patches.h,
   superquadric_midway_wall_gradient.h). GPL v2 or later, like LIGGGHTS.

   sidata fields
     reads : i, radi, primitive_wall_type, primitive_wall_param,
             primitive_wall_omega; meshes: mesh, j (the triangle),
             contact_point
     writes: is_non_spherical, deltan, en, delta, contact_point, curvature
             (reff, radius_i, radius_j = 0, the gradient), reff, v_j (the
             wall's velocity at the contact point)
------------------------------------------------------------------------- */

#ifndef SUPERQUADRIC_MIDWAY_WALL_CONTACTS_H_
#define SUPERQUADRIC_MIDWAY_WALL_CONTACTS_H_

#include "superquadric_midway_surface_core.h"
#include "primitive_wall_definitions.h"
#include "tri_mesh.h"
#include "superquadric_midway_mesh_patches.h"
#include "superquadric_midway_triangle.h"
#include "superquadric_midway_wall_gradient.h"
#include <cmath>
#include <cstdio>

namespace LIGGGHTS {
namespace ContactModels
{
  class SqmidwayWallContacts : public SqmidwaySurfaceCore
  {
  protected:
    SqmidwayWallContacts(LAMMPS * lmp, IContactHistorySetup * hsetup, ContactModelBase * cmb) :
        SqmidwaySurfaceCore(lmp, hsetup, cmb), warned_degenerate(false)
    {}

    sqmidway::FlatPatchClaims patchClaims;  // meshes: the flat patches each particle touches in this pass
    bool warned_degenerate;
    double wallVelocity[3];  // scratch for sidata.v_j: the wall's velocity at the current contact point

    // A point of the axis of a primitive cylinder, level with x along the axis. Stock's Cylinder<axis>
    // convention: param = (radius, centre coordinate (axis+1)%3, centre coordinate (axis+2)%3).
    static sqmidway::Vec3 cylinderAxisPoint(int axis, const double * param, sqmidway::Vec3 x)
    {
      x[(axis + 1) % 3] = param[1];
      x[(axis + 2) % 3] = param[2];
      return x;
    }

    // Stores a solved wall contact: deltan, contact_point, the curvature (R_i; the wall's own is 0) and,
    // with a normal model that supplies the weight w(delta, R*) of its potential, the force and torque per unit
    // normal force, -grad(delta + w R*)
    // (superquadric_midway_wall_gradient.h). False, with zero overlap, if there is no contact or the
    // solve failed (counted).
    bool publishWallContact(SurfacesIntersectData & sidata, const sqmidway::WallContact & w,
                            const sqmidway::Shape & shape, const sqmidway::Pose & pose)
    {
      const bool contact = w.status == sqmidway::ContactStatus::CONTACT;
      recordWallSolve(sidata.i, w.status == sqmidway::ContactStatus::FAILED);
      sidata.deltan = contact ? w.overlap : 0.0;
      if (contact) put(w.contactPoint, sidata.contact_point);
      ContactCurvature & curvature = sidata.curvature;
      const double radius = w.particleRadius > 0.0 ? w.particleRadius : sidata.radi;
      curvature.reff = contact ? w.effectiveRadius : radius;
      curvature.radius_i = radius;
      curvature.radius_j = 0.0;
      curvature.gradient_valid = false;
      sqmidway::WallGradient g;
      if (contact && radiusWeight &&
          sqmidway::wallPotentialGradient(shape, pose, w, radiusWeight(w.overlap, w.effectiveRadius), solver, g)) {
        curvature.gradient_valid = true;
        put(-1.0 * g.centre, &curvature.gradient[0]);
        put(-1.0 * g.rotation, &curvature.gradient[3]);
        put(sqmidway::Vec3{}, &curvature.gradient[6]);
      }
      return contact;
    }

    // Primitive wall (fix wall/gran calls checkSurfaceIntersect with is_wall, patches/0003): the exact
    // contact with the plane, or with the inside of the cylinder, of sidata.primitive_wall_type/param.
    // Writes deltan, en, delta and contact_point (see publishWallContact); false if there is no contact.
    bool primitiveWallContact(SurfacesIntersectData & sidata)
    {
      using namespace PRIMITIVE_WALL_DEFINITIONS;
      sidata.is_non_spherical = true;
      cache->reserve(atom->nmax);  // no reallocation below: shapeOf's references stay valid
      const int i = sidata.i, type = sidata.primitive_wall_type;
      const double * const param = sidata.primitive_wall_param;
      const sqmidway::Vec3 x{atom->x[i][0], atom->x[i][1], atom->x[i][2]};
      const sqmidway::Shape & shape = shapeOf(i);
      const sqmidway::Pose & pose = poseOf(i, shape);
      sqmidway::WallContact w;
      if (type == XPLANE || type == YPLANE || type == ZPLANE) {
        sqmidway::Vec3 point = x, normal;
        point[type] = param[0];
        normal[type] = x[type] > param[0] ? 1.0 : -1.0;  // towards the particle's side, as stock's Plane
        w = sqmidway::contactWithPlane(shape, pose, point, normal, solver);
      } else if (type == XCYLINDER || type == YCYLINDER || type == ZCYLINDER) {
        const int axis = type - XCYLINDER;
        const double radius = param[0];  // > 0, checked by fix wall/gran (patches/0003)
        const sqmidway::Vec3 axisPoint = cylinderAxisPoint(axis, param, x);
        const double distance = norm(x - axisPoint);
        if (!(distance < radius)) {
          char msg[300];
          snprintf(msg, sizeof msg, "surface superquadric/midway: particle %d is outside the primitive %s (its centre "
                   "is %g from the axis, radius %g); only contacts with the inside of a cylinder are supported",
                   (int)atom->tag[i], wallString[type], distance, radius);
          error->one(FLERR, msg);
        }
        sqmidway::Vec3 direction;
        direction[axis] = 1.0;
        w = sqmidway::contactInsideCylinder(shape, pose, axisPoint, direction, radius, solver, diag);
      } else
        error->one(FLERR, "surface superquadric/midway: unknown primitive wall type");
      if (!publishWallContact(sidata, w, shape, pose)) return false;
      publishWallNormal(sidata, w, x);
      return true;
    }

    // en (into the particle) and delta (centre minus contact point, along en), from which fix wall/gran's
    // compute_force takes en again.
    static void publishWallNormal(SurfacesIntersectData & sidata, const sqmidway::WallContact & w, const sqmidway::Vec3 & x)
    {
      const sqmidway::Vec3 en = -w.normal;
      put(en, sidata.en);
      put(dot(x - w.contactPoint, en) * en, sidata.delta);
    }

    // In surfacesIntersect, after compute_force has set radi to the volume-equivalent radius and v_j to
    // the fix's wall velocity. Primitive walls were solved in primitiveWallContact; a cylinder turned by
    // `shear` moves with omega x r at the contact point.
    void wallContact(SurfacesIntersectData & sidata)
    {
      sidata.is_non_spherical = true;
      cache->reserve(atom->nmax);
      if (sidata.mesh) {
        meshWallVelocity(sidata);
      } else if (sidata.primitive_wall_omega) {
        const int axis = sidata.primitive_wall_type - PRIMITIVE_WALL_DEFINITIONS::XCYLINDER;
        const double * const om = sidata.primitive_wall_omega;
        const sqmidway::Vec3 cp{sidata.contact_point[0], sidata.contact_point[1], sidata.contact_point[2]};
        const sqmidway::Vec3 r = cp - cylinderAxisPoint(axis, sidata.primitive_wall_param, cp);
        put(cross(sqmidway::Vec3{om[0], om[1], om[2]}, r), wallVelocity);
        sidata.v_j = wallVelocity;
      }
      sidata.reff = reffIsCurvature ? sidata.curvature.reff : sidata.radi;
    }

    // Mesh triangle sidata.j within the particle's bounding sphere (fix wall/gran, patches/0011): the
    // contact with its face, an edge or a corner (sqmidway::contactWithTriangle). A face contact counts once
    // per plane for the particle, so a flat patch of triangles counts once (superquadric_midway_mesh_patches.h);
    // a shallow contact straddling an edge, and one across an edge or corner the mesh marks inactive (shared
    // with a coplanar neighbour), is the face's. Writes what primitiveWallContact writes; false if there is
    // no contact.
    bool meshTriangleContact(SurfacesIntersectData & sidata)
    {
      sidata.is_non_spherical = true;
      cache->reserve(atom->nmax);
      const int i = sidata.i, tri = sidata.j;
      TriMesh * const mesh = sidata.mesh;
      sqmidway::Vec3 node[3];
      for (int k = 0; k < 3; ++k) {
        double n[3];
        mesh->node(tri, k, n);
        node[k] = sqmidway::Vec3{n[0], n[1], n[2]};
      }
      if (sqmidway::isDegenerateTriangle(node[0], node[1], node[2])) {
        ++diag.degenerateTriangles;
        warnDegenerate(mesh->id(tri));
        return false;
      }
      const sqmidway::Shape & shape = shapeOf(i);
      const sqmidway::Pose & pose = poseOf(i, shape);
      double faceNormal[3];
      mesh->surfaceNorm(tri, faceNormal);
      sqmidway::Vec3 face{faceNormal[0], faceNormal[1], faceNormal[2]};
      if (dot(pose.centre - node[0], face) < 0.0) face = -face;  // towards the particle
      sqmidway::TriangleFeatures active;
      for (int k = 0; k < 3; ++k) {
        active.edge[k] = mesh->edgeActive(tri, k);
        active.corner[k] = mesh->cornerActive(tri, k);
      }
      const sqmidway::TriangleContact c = sqmidway::contactWithTriangle(shape, pose, node, face, solver, active);
      if (c.feature == sqmidway::TriangleFeature::FACE &&
          !patchClaims.claim(i, atom->tag[i], update->ntimestep, tri, face, dot(face, node[0]),
                             1e-9 * shape.volumeEquivalentRadius)) {
        ++diag.meshDuplicates;
        return false;
      }
      if (!publishWallContact(sidata, c.wall, shape, pose)) return false;
      publishWallNormal(sidata, c.wall, pose.centre);
      return true;
    }

    // A moving mesh moves with the barycentric interpolation of its node velocities at the contact point;
    // a fixed one leaves v_j as fix wall/gran set it (zero).
    void meshWallVelocity(SurfacesIntersectData & sidata)
    {
      MultiVectorContainer<double,3,3> * const nodeVelocity =
          sidata.mesh->prop().getElementProperty<MultiVectorContainer<double,3,3> >("v");
      if (!nodeVelocity) return;
      const int tri = sidata.j;
      double node[3][3];
      for (int k = 0; k < 3; ++k) sidata.mesh->node(tri, k, node[k]);
      const sqmidway::Vec3 weight = sqmidway::barycentricWeights(
          sqmidway::Vec3{sidata.contact_point[0], sidata.contact_point[1], sidata.contact_point[2]},
          sqmidway::Vec3{node[0][0], node[0][1], node[0][2]}, sqmidway::Vec3{node[1][0], node[1][1], node[1][2]},
          sqmidway::Vec3{node[2][0], node[2][1], node[2][2]});
      double ** const v = nodeVelocity->begin()[tri];
      for (int d = 0; d < 3; ++d) wallVelocity[d] = weight[0] * v[0][d] + weight[1] * v[1][d] + weight[2] * v[2][d];
      sidata.v_j = wallVelocity;
    }

    void warnDegenerate(int triangleId)
    {
      if (warned_degenerate) return;
      warned_degenerate = true;
      char msg[240];
      snprintf(msg, sizeof msg, "surface superquadric/midway: mesh triangle %d (and maybe others) is degenerate (zero "
               "area or a sliver): it gives no contact force (counted, see the summary at exit)", triangleId);
      error->warning(FLERR, msg);
    }
  };
}
}

#endif // SUPERQUADRIC_MIDWAY_WALL_CONTACTS_H_
