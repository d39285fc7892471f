// pbpr-batch's man page text beyond the option tables: the description, the
// environment, examples (manual.h). The options themselves come from the
// same CLI11 tables as --help.

#include "manual.h"

#include "common/main.h"

namespace pbpr::cli {

app::Manual batchManual() {
  app::Manual m;
  m.description = {
      "pbpr-batch renders point clouds headless, through EGL or OSMesa with no window: pass one "
      "(E-IBPR: a hole-free surface and its normals from the raw points, no mesh and no "
      "precomputed normals) and pass two (painterly brush strokes over it, from a style). It "
      "describes inputs (info) and the file formats it reads (formats), renders one frame (render) "
      "or a sequence: a turntable (turntable) or along a camera path (path; paths writes a "
      "turntable, dolly, crane or fly-over of a cloud as a path file to start from), "
      "converts inputs to binary PLY, LAS, LAZ or COPC (convert), compares images (compare) and "
      "reports the GL context (gl-info).",
      "INPUT is a point file (PLY, PCD, LAS 1.0 to 1.4, PTX, E57, OBJ vertices, text XYZ[RGB]), a "
      "Stanford .conf alignment, or builtin:scene, builtin:sphere or builtin:dense:N (a scanned "
      "surface of N points, e.g. builtin:dense:20M); several INPUTs are merged, each file a scan. "
      "Write negative coordinates with '=': --eye=-1,0,3.",
      "Styles are JSON presets (the built-in ones, or a file); --set KEY=VALUE overrides one key. "
      "The documentation (docs/ in the source) has the formats, the settings and the styles."};
  m.environment = {{app::kBackendVariable.first, app::kBackendVariable.second},
                   {app::kGlChecksVariable.first, app::kGlChecksVariable.second},
                   {"SLURM_ARRAY_TASK_ID",
                    "The shard index of turntable and path --shard auto/N (a Slurm array job)."},
                   {"JOB_COMPLETION_INDEX",
                    "The shard index of turntable and path --shard auto/N when SLURM_ARRAY_TASK_ID "
                    "is not set (a "
                    "Kubernetes Indexed Job)."}};
  m.examples = {
      {"pbpr-batch render builtin:scene -o scene.png",
       "A painterly frame of the built-in scene, 512 x 512, in the default style."},
      {"pbpr-batch render scan.ply -o scan.png --style impasto --width 1920 --height 1080",
       "A file, in the impasto style, at 1920 x 1080."},
      {"pbpr-batch render scan.ply -o scan.png --palette-from painting.jpg",
       "A file, its strokes pulled toward the 8 main colours of a painting."},
      {"pbpr-batch render bun.conf -o normals.png --effect normal --denoise light",
       "Pass one alone (shaded E-IBPR) of aligned scans, lightly denoised."},
      {"pbpr-batch turntable builtin:scene -o out --frames 36 --video out/turn.mp4",
       "36 frames of a turn into out/, and a video of them."},
      {"pbpr-batch paths dolly builtin:scene -o dolly.json --duration 4",
       "A dolly toward the built-in scene as a camera path file (docs/camera-paths.md)."},
      {"pbpr-batch path builtin:scene --camera-path dolly.json -o out --fps 24 --video "
       "out/path.mp4",
       "The path's 96 frames into out/, and a video of them."},
      {"pbpr-batch info cloud.las --json", "What a file holds, as JSON."},
      {"pbpr-batch formats", "The file formats: extensions, probe, readers, what they hold."},
      {"pbpr-batch compare a.png b.png --diff diff.png", "PSNR, SSIM and a difference image."}};
  m.seeAlso = {"pbpr-viewer(1)", "pbpr-bench(1)"};
  return m;
}

}  // namespace pbpr::cli
