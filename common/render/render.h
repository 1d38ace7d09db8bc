#pragma once
// Headless pictures of meshes: a CPU rasterizer (orthographic camera,
// z-buffer, per-pixel Lambert shading with a little ambient, supersampling),
// colour maps, marked points, lines between two meshes, a text-free colour
// bar, PNG encoding through libpng, and a PLY export of the same scene.
//
//   pfc::Scene scene;
//   scene.meshes.push_back({&mesh, pfc::field_colors(k, range), {}});
//   pfc::Image image = pfc::render_scene(scene, params);
//   pfc::write_png("k.png", image);
//
// Pixel coordinates: x to the right, y downwards, (0, 0) the top-left corner
// of the top-left pixel. Everything is single-threaded and deterministic:
// the same scene gives the same bytes.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/envelope.h"
#include "io/map.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "core/mesh.h"

namespace CLI {
class App;
}

namespace pfc {

// A colour, components in [0, 1] (sRGB, as written to the PNG).
struct Color {
  float r = 0, g = 0, b = 0;
};

// "white", "black", "grey"/"gray", "#rrggbb" or "r,g,b" (0..255); throws pfc::Error otherwise.
Color parse_color(const std::string& spec);

// Diverging blue-white-red: t = -1 blue, 0 white, +1 red (clamped).
Color diverging_color(double t);
// The i-th of a sequence of distinct saturated hues (golden-angle steps), i >= 0.
Color pair_color(int i);
// Evaluation classes: "correct" green, "symmetric" orange, "mismatch" red, other grey.
Color class_color(const std::string& cls);

// A range of field values mapped to the colour map: lo -> blue, hi -> red.
struct FieldRange {
  double lo = -1;
  double hi = 1;
};
// Symmetric about 0: [-q, q], q = the `percentile` (in [0, 100]) of |f|
// (#V values; non-finite values ignored); q = 1 if that is 0.
FieldRange symmetric_range(const std::vector<double>& field, double percentile);
// Per-vertex colours of `field` (#V values): the midpoint of the range is white.
std::vector<Color> field_colors(const std::vector<double>& field, const FieldRange& range);

// Where the camera looks from.
struct ViewParams {
  Eigen::Vector3d eye{1, 0, 0};  // direction from the scene towards the camera (any length)
  Eigen::Vector3d up{0, 0, 1};   // world direction shown upwards (made orthogonal to eye)
};
// "side" (eye +x, up +z: TOSCA animals are z-up, long along y), "other-side"
// (eye -x), "front" (eye +y), "back" (eye -y), "top" (eye +z, up +y),
// "bottom", or "x,y,z" (eye direction; up +z, or +y when the eye is along z).
// Throws pfc::Error on anything else.
ViewParams parse_view(const std::string& spec);

// An orthographic camera mapping world points to pixels.
struct Camera {
  Eigen::Vector3d right_{0, 1, 0};  // unit world direction of +x on screen
  Eigen::Vector3d up_{0, 0, 1};     // unit world direction of -y on screen (upwards)
  Eigen::Vector3d eye_{1, 0, 0};    // unit world direction towards the viewer
  Eigen::Vector3d center_{0, 0, 0}; // world point at the viewport centre, mesh units
  double scale_ = 1;                // pixels per mesh unit
  double cx_ = 0, cy_ = 0;          // viewport centre, pixels

  // (x, y) pixels and depth (mesh units, larger = nearer the viewer).
  Eigen::Vector3d project(const Eigen::Vector3d& p) const;
};

// A rectangle of the image, pixels.
struct Viewport {
  double x0 = 0, y0 = 0, width = 0, height = 0;
};

// Cameras looking at `meshes` (one per mesh) from `view`, mesh i centred in
// viewport i, all with one scale: the largest such that every mesh's
// projected extent fits its viewport less `margin` (fraction of the viewport
// size on each side).
std::vector<Camera> fit_cameras(const std::vector<const Mesh*>& meshes,
                                const std::vector<Viewport>& viewports, const ViewParams& view,
                                double margin);

// An RGB image, 8 bits per channel, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 * width * height bytes

  const std::uint8_t* pixel(int x, int y) const { return &rgb[3 * (size_t(y) * width + x)]; }
};

// PNG bytes of `image` (8-bit RGB, no time or text chunks: same image, same bytes).
std::string encode_png(const Image& image);
// encode_png, written atomically (OUT.tmp, rename); "-" = stdout.
void write_png(const std::string& path, const Image& image);

// A point drawn on a mesh.
enum class MarkKind { Min, Max, Saddle };
struct Mark {
  int vertex = -1;               // 0-based vertex id of the mesh
  MarkKind kind = MarkKind::Max; // shape: min = square, max = disc, saddle = diamond
  Color color{0.85f, 0.1f, 0.1f};  // fill; the outline is dark
};
// Default fills: minima blue, maxima red, saddles green.
Color mark_color(MarkKind kind);

// A mesh of the scene, with its per-vertex colours and marks.
struct SceneMesh {
  const Mesh* mesh = nullptr;
  std::vector<Color> colors;  // #V colours, or empty: light grey
  std::vector<Mark> marks;
};

// A line from marks[a] of meshes[0] to marks[b] of meshes[1].
struct Link {
  int a = -1;  // 0-based index into meshes[0].marks
  int b = -1;  // 0-based index into meshes[1].marks
  Color color{0.2f, 0.2f, 0.2f};
};

struct Scene {
  std::vector<SceneMesh> meshes;  // 1 or 2 meshes, side by side left to right
  std::vector<Link> links;        // needs 2 meshes
  bool color_bar = false;         // a vertical colour bar at the right edge
  FieldRange bar_range;           // the range it shows (a tick at 0 if inside)
};

enum class HiddenMarks { Dim, Omit, Show };
HiddenMarks parse_hidden_marks(const std::string& name);  // "dim" | "omit" | "show"

struct RenderParams {
  int width = 800;                   // output image width, pixels
  int height = 800;                  // output image height, pixels
  int supersample = 3;               // samples per pixel along each axis (1..4)
  Color background{1, 1, 1};         // colour where no mesh is
  ViewParams view;                   // camera direction
  double margin = 0.04;              // empty border, fraction of each viewport's size per side
  double marker_radius = 0;          // marker radius, pixels; 0 = auto (height / 110, at least 4)
  double line_width = 0;             // line width, pixels; 0 = auto (height / 400, at least 1.5)
  HiddenMarks hidden = HiddenMarks::Dim;  // marks behind the surface: dimmed, omitted or shown
  double hidden_alpha = 0.3;         // opacity of dimmed marks, in [0, 1]
  double depth_tolerance = 0.01;     // a mark is visible if no surface is nearer the viewer by
                                     // more than this fraction of the mesh's bounding-box diagonal
  double ambient = 0.25;             // ambient light, fraction of the base colour
};

// The picture of `scene`. Throws pfc::Error on bad parameters (size, marks
// out of range, links without two meshes).
Image render_scene(const Scene& scene, const RenderParams& params);

// The same scene as binary PLY files for a real viewer (MeshLab): `path`
// gets all meshes (mesh i shifted along the camera's right direction so they
// sit side by side as in the picture) with vertex colours, and every mark as
// a small coloured sphere; `lines_path` (if not empty) gets the links as
// edges with colours. Both atomic.
void write_scene_ply(const std::string& path, const std::string& lines_path, const Scene& scene,
                     const RenderParams& params);

// ---- marks from pfc files ---------------------------------------------------
// Marks from a pfc.critical (critical cells; saddles only with
// `include_saddles`) or pfc.persistence (its "features") document, checked
// against `mesh` (fingerprint). `path` names the file in errors.
std::vector<Mark> marks_from_document(const json& doc, const MeshInfo& mesh,
                                      const std::string& path, bool include_saddles);

// Marks and links of a pfc.matches file: pair i gives marks i on both meshes
// (shape from the feature types, fill pair_color(i)) and link i (colour
// pair_color(i), or class_color of pair i's "class" when `evaluation` (a
// pfc.evaluation document) is not null; its pairs must be those of `matches`).
struct MatchMarks {
  std::vector<Mark> a;      // on mesh a
  std::vector<Mark> b;      // on mesh b
  std::vector<Link> links;  // a[i] -> b[i]
};
MatchMarks marks_from_matches(const Matches& matches, const json* evaluation,
                              const std::string& evaluation_path);

// ---- a dense map's picture: a pattern on A, carried to B -------------------
// The pattern is a function of a point's texture coordinate u (its position
// in A's bounding box, divided by the box's longest side: u in [0, 1]^3 along
// the longest axis): the base colour is u itself, spread per axis over the
// box (so left and right, front and back, top and bottom differ: a mirrored
// map shows), darkened on alternate cells of a 3D checker of `cells` cubes
// along the longest side (so a tear or a local fold shows as broken squares).
struct TransferPattern {
  Eigen::Vector3d origin{0, 0, 0};  // A's bounding-box minimum, mesh units of A
  Eigen::Vector3d extent{1, 1, 1};  // its side lengths divided by the longest (each in (0, 1])
  double longest = 1;               // the longest side, mesh units of A
  int cells = 8;                    // checker cubes along the longest side (>= 1)
};
TransferPattern transfer_pattern(const Mesh& mesh_a, int cells);
// The texture coordinates of A's vertices (#V(A)).
std::vector<Eigen::Vector3d> transfer_coordinates(const Mesh& mesh_a, const TransferPattern& pattern);
// The colour of texture coordinate u.
Color pattern_color(const Eigen::Vector3d& u, const TransferPattern& pattern);
// B's texture coordinates through the map: for vertex j of B, the
// barycentric blend of `coords_a` (#V(A)) over face b_to_a[j].face of
// `faces_a` (A's face list, core/mesh order). Throws pfc::Error on a face out
// of range or a map of the wrong size.
std::vector<Eigen::Vector3d> coordinates_through_map(const std::vector<Eigen::Vector3d>& coords_a,
                                                     const std::vector<Triangle>& faces_a,
                                                     const std::vector<SurfacePoint>& b_to_a);

// ---- pfc-render: one entry point per subcommand -----------------------------
// The options every subcommand shares, as given on the command line.
struct RenderOptions {
  std::string output = "-";          // PNG file, "-" = stdout
  std::string size;                  // "WxH", pixels; empty = the subcommand's default
  std::string view = "side";         // parse_view
  std::string background = "white";  // parse_color
  std::string hidden = "dim";        // parse_hidden_marks
  std::string ply;                   // scene PLY (write_scene_ply); empty = none
  RenderParams params;
};
// Declares those options on a subcommand (`default_size` "WxH" for the help).
void add_render_options(CLI::App& app, RenderOptions& options, const std::string& default_size);
// Sets options.params from the strings; width x height = `size` or the
// defaults. Throws pfc::Error on a bad --size, view, colour or mode.
void apply_render_options(RenderOptions& options, int default_width, int default_height);

// field: `mesh` coloured by `values` (#V) on the symmetric_range of
// `percentile`, or on `range` ("LO,HI", when not empty; pfc::Error if bad), with the colour bar.
Scene run_render_field(const Mesh& mesh, const std::vector<double>& values, double percentile,
                       const std::string& range);
// points: `file`'s mesh with the marks of the pfc.critical or pfc.persistence
// file `points_path` (saddles with `saddles`), coloured by the field `field`
// of `file` (read from `path`) when not empty.
Scene run_render_points(const MeshFile& file, const std::string& path, const std::string& points_path,
                        bool saddles, const std::string& field);
// matches: meshes a and b side by side with the pairs of `matches` (fingerprints
// checked; `matches_path` names it in errors), lines coloured by the classes of
// the pfc.evaluation file `evaluation_path` when not empty.
Scene run_render_matches(const Matches& matches, const std::string& matches_path, const Mesh& mesh_a,
                         const Mesh& mesh_b, const std::string& evaluation_path);
// transfer: meshes a and b of `map` side by side (fingerprints checked;
// `map_path` names it in errors), a in its own pattern (`cells` checker cubes
// along its longest side), b coloured through the map's b_to_a.
Scene run_render_transfer(const DenseMap& map, const std::string& map_path, const Mesh& mesh_a,
                          const Mesh& mesh_b, int cells);
// The picture of `scene` to options.output and, with options.ply, the scene
// PLY; with `lines` also the links to <ply without .ply>.lines.ply.
void write_render(const Scene& scene, const RenderOptions& options, bool lines);

}  // namespace pfc
