// What pbpr-viewer's window shows (views.h): the orbit camera and the
// views, pass one's AOVs turned into images (false colour, line fields).

#include "views.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "common/turntable_camera.h"

namespace pbpr::viewer {

Camera orbitCamera(const Orbit& orbit, const Renderer& renderer, float aspect, UpAxis up) {
  const WorldSphere b = renderer.framingSphere();
  app::TurntableOrbit turn = app::orbitAbout(up == UpAxis::Auto ? renderer.upAxis() : up);
  turn.elevationDegrees = orbit.pitch;
  Camera c =
      app::turntableCamera({b.centre + glm::dvec3(orbit.pan), b.radius}, aspect, turn, orbit.yaw);
  c.eye = c.target + (c.eye - c.target) * static_cast<double>(orbit.zoom);
  c.nearPlane = c.farPlane = 0.0f;
  return c;
}

Camera viewCamera(const App& app, const Renderer& renderer, float aspect) {
  return app.path.view ? *app.path.view : orbitCamera(app.orbit, renderer, aspect, app.upAxis);
}

Orbit orbitFromCamera(const Camera& camera, const Renderer& renderer, float aspect, UpAxis up) {
  const WorldSphere b = renderer.framingSphere();
  const glm::dvec3 offset = camera.eye - camera.target;
  const double distance = glm::length(offset);
  // The offset in the orbit's frame: its axis, and where yaw 0 and 90 lie
  // (the eye of orbitCamera at pitch 0).
  const UpAxis axis = up == UpAxis::Auto ? renderer.upAxis() : up;
  const glm::dvec3 a(upVector(axis)), u(-viewDirection(axis)), w = glm::cross(a, u);
  Orbit orbit;
  orbit.pan = glm::vec3(camera.target - b.centre);
  orbit.yaw =
      static_cast<float>(glm::degrees(std::atan2(glm::dot(offset, w), glm::dot(offset, u))));
  orbit.pitch = std::clamp(
      static_cast<float>(glm::degrees(std::asin(glm::dot(offset, a) / distance))), -89.0f, 89.0f);
  const Camera framed =
      orbitCamera(Orbit{0.0f, orbit.pitch, 1.0f, orbit.pan}, renderer, aspect, axis);
  const double framing = glm::length(framed.eye - framed.target);
  orbit.zoom = std::clamp(static_cast<float>(distance / framing), 0.05f, 20.0f);
  return orbit;
}

void orbitWithMouse(App& app, const Renderer& renderer, float aspect) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse) return;
  const bool moves = ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
                     ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                     ImGui::IsMouseDragging(ImGuiMouseButton_Middle) || io.MouseWheel != 0.0f;
  if (moves && app.path.view && app.hasCloud) {
    app.orbit = orbitFromCamera(*app.path.view, renderer, aspect, app.upAxis);
    app.path.view.reset();
    app.path.playing = false;
  }
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    app.orbit.yaw -= io.MouseDelta.x * 0.4f;
    app.orbit.pitch = std::clamp(app.orbit.pitch + io.MouseDelta.y * 0.4f, -89.0f, 89.0f);
  }
  if (app.hasCloud && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                       ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
    const Camera c = orbitCamera(app.orbit, renderer, aspect, app.upAxis);
    const glm::vec3 fwd = glm::normalize(c.target - c.eye);
    const glm::vec3 right = glm::normalize(glm::cross(fwd, c.up));
    const glm::vec3 up = glm::cross(right, fwd);
    const float scale = glm::length(c.target - c.eye) * 0.0015f;
    app.orbit.pan += (-right * io.MouseDelta.x + up * io.MouseDelta.y) * scale;
  }
  if (io.MouseWheel != 0.0f)
    app.orbit.zoom = std::clamp(app.orbit.zoom * std::pow(0.9f, io.MouseWheel), 0.05f, 20.0f);
}

namespace {

// Normals as colour, (n + 1) / 2, black off the surface.
cv::Mat normalsImage(const Renderer& renderer) {
  const cv::Mat n = renderer.readAov(Aov::Normal);
  cv::Mat bgr, out;
  cv::cvtColor(n, bgr, cv::COLOR_RGB2BGR);
  bgr.convertTo(out, CV_8UC3, 127.5, 127.5);
  out.setTo(cv::Scalar::all(0), renderer.readAov(Aov::Depth) <= 0.0f);
  return out;
}

// A scalar AOV (depth, counts) in false colour over its range, black where 0.
cv::Mat falseColourImage(const Renderer& renderer, Aov aov) {
  const cv::Mat v = renderer.readAov(aov);
  double lo = 0, hi = 1;
  cv::minMaxLoc(v, &lo, &hi, nullptr, nullptr, v > 0.0f);
  cv::Mat g, out;
  v.convertTo(g, CV_8U, 255.0 / std::max(hi - lo, 1e-12), -lo * 255.0 / std::max(hi - lo, 1e-12));
  cv::applyColorMap(g, out, cv::COLORMAP_VIRIDIS);
  out.setTo(cv::Scalar::all(0), v <= 0.0f);
  return out;
}

// The principal direction e1 as short lines over pass one, one every 12 pixels.
cv::Mat lineFieldImage(const Renderer& renderer, const cv::Mat& color) {
  cv::Mat out = color.clone();
  const cv::Mat e1 = renderer.readAov(Aov::E1);
  const cv::Mat depth = renderer.readAov(Aov::Depth);
  const int step = 12;
  for (int y = step / 2; y < e1.rows; y += step) {
    for (int x = step / 2; x < e1.cols; x += step) {
      if (depth.at<float>(y, x) <= 0.0f) continue;
      const cv::Vec3f d = e1.at<cv::Vec3f>(y, x);
      const cv::Point2f dir(d[0], -d[1]);  // eye x right, y up; image y down
      const float len = std::hypot(dir.x, dir.y);
      if (len < 1e-3f) continue;
      const cv::Point2f h = dir * (0.45f * step / len);
      cv::line(out, cv::Point2f(float(x), float(y)) - h, cv::Point2f(float(x), float(y)) + h,
               cv::Scalar(40, 40, 200), 1, cv::LINE_AA);
    }
  }
  return out;
}

// The reduced buffer's normals, magnified to `size` with nearest sampling.
cv::Mat bufferImage(const Renderer& renderer, cv::Size size) {
  const std::vector<cv::Mat> buffer = renderer.readClusterBuffer();
  cv::Mat n3;
  cv::cvtColor(buffer[1], n3, cv::COLOR_RGBA2BGR);
  cv::Mat small;
  n3.convertTo(small, CV_8UC3, 127.5, 127.5);
  cv::Mat valid;
  cv::extractChannel(buffer[3], valid, 3);
  small.setTo(cv::Scalar::all(0), valid < 0.5f);
  cv::Mat out;
  cv::resize(small, out, size, 0, 0, cv::INTER_NEAREST);
  return out;
}

}  // namespace

cv::Mat renderView(App& app, Renderer& renderer, const Camera& camera, const Style& style,
                   bool profile) {
  EibprSettings e = style.eibpr;
  e.profile = profile;
  // The window shows the background: a style's transparent background is
  // pbpr-batch's (RGBA files); it is kept in the style the viewer saves.
  e.transparentBackground = false;
  PainterlySettings p = style.painterly;
  // A view that follows a path draws a frame of it, as pbpr-batch path does.
  p.post = app.path.view ? p.post.resolvedForSequence() : p.post.resolvedForStill();
  // Sizes in first_frame units: from the path's first key while following
  // it; a still (the orbit) takes its own camera in the renderer.
  if (app.path.view && !app.path.path.keys.empty())
    p = p.resolvedForFirstFrame(app.path.path.cameraAt(app.path.path.frameTime(0, 1)), e.height);
  if (app.view == View::Painting || app.view == View::StrokesAlone) {
    if (app.view == View::StrokesAlone) {
      p.overPassOne = false;
      p.underpaint = 0.0f;
      p.post = PostSettings{};
      p.post.canvasGrain = false;
      p.post.edgeDarkening = false;
      p.post.saturation = 1.0f;
    }
    Frame f = renderer.renderPainterly(camera, e, p);
    app.stats = f.stats;
    return f.color;
  }
  Frame f = renderer.render(camera, e);
  app.stats = f.stats;
  switch (app.view) {
    case View::PassOne: return f.color;
    case View::Normals: return normalsImage(renderer);
    case View::Depth: return falseColourImage(renderer, Aov::Depth);
    case View::Counts: return falseColourImage(renderer, Aov::Count);
    case View::E1Field: return lineFieldImage(renderer, f.color);
    default: return bufferImage(renderer, f.color.size());
  }
}

}  // namespace pbpr::viewer
