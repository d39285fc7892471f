// The numbers GLSL needs and C++ must agree with, in one table: vertex
// attribute locations, shader storage bindings and the render targets'
// colour attachments. Valid C++ and GLSL alike: gl::ShaderSource puts it
// before every shader, and passes/resources.h names each value for C++.
// A pass hands data on through these names, never through a bare number.
#ifndef PBPR_SHADER_BINDINGS_H
#define PBPR_SHADER_BINDINGS_H

// Vertex attributes of a point cloud on the GPU (GpuPointCloud). The
// cloud's own Normal is the file's (NormalMode::File); the anchors' is
// their frame's.
#define PBPR_ATTRIBUTE_POSITION 0  // vec3, cloud-local coordinates
#define PBPR_ATTRIBUTE_COLOR 1     // normalised RGB8
#define PBPR_ATTRIBUTE_NORMAL 2    // the point's frame (anchors): unit normal
#define PBPR_ATTRIBUTE_E1 3        //   principal direction
#define PBPR_ATTRIBUTE_DENSITY 4   //   points per unit area

// Shader storage: the compute point path and the resolve that reads it.
#define PBPR_STORAGE_POSITIONS 0  // the cloud's positions (3 floats a point)
#define PBPR_STORAGE_COLORS 1     // the cloud's colours (RGB8 packed)
#define PBPR_STORAGE_DEPTHS 2     // nearest depth per buffer pixel (float bits)
#define PBPR_STORAGE_COUNTS 3     // points per buffer pixel
#define PBPR_STORAGE_MAX_COUNT 4  // the largest of them
#define PBPR_STORAGE_MOMENTS 5    // 13 fixed-point sums per buffer pixel
#define PBPR_STORAGE_RANGES 6     // the selected ranges of a window
#define PBPR_STORAGE_COVERED 7    // buffer pixels reached (the blank-frame guard)
#define PBPR_STORAGE_NORMALS 8    // the file's normals (3 floats a point; NormalMode::File)

// The compute path's fixed-point sums a buffer pixel: count, q (3), q q^T
// (6), colour (3), the file's normal (3).
#define PBPR_MOMENTS_PER_PIXEL 16

// The topology pass's small islands (topology.frag): a piece of the buffer
// at most this many pixels across with empty pixels all round is not
// surface, in a buffer larger on its smaller side than an island and its
// empty ring (PBPR_TOPOLOGY_ISLAND + 2).
#define PBPR_TOPOLOGY_ISLAND 8

// The resolved cluster buffer's colour attachments (resolve.frag writes).
#define PBPR_RESOLVED_POSITION 0  // eye xyz, own cluster count
#define PBPR_RESOLVED_NORMAL 1    // unit normal, surface variation
#define PBPR_RESOLVED_E1 2        // principal direction, anisotropy
#define PBPR_RESOLVED_COLOR 3     // mean colour, valid
#define PBPR_RESOLVED_EIGEN 4     // eigenvalues ascending, points

// The raster path's moment sums (moments.frag writes).
#define PBPR_MOMENTS_0 0  // sum q (xyz), count
#define PBPR_MOMENTS_1 1  // sum qx qx, qy qy, qz qz, qx qy
#define PBPR_MOMENTS_2 2  // sum qx qz, qy qz, colour r, g
#define PBPR_MOMENTS_3 3  // sum colour b, sum of the file's normals (xyz, eye space)

// The screen targets of the surface pass (surface.frag writes): the AOVs.
#define PBPR_SCREEN_COLOR 0   // shaded RGBA8
#define PBPR_SCREEN_NORMAL 1  // eye-space normal
#define PBPR_SCREEN_DEPTH 2   // linear eye depth
#define PBPR_SCREEN_E1 3      // principal direction
#define PBPR_SCREEN_COUNT 4   // cluster count

#endif
