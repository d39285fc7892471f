// The renderer's side of a streamed cloud (pbpr/stream.h): before each
// frame, the nodes its camera selects become the renderer's cloud, one
// level-of-detail chunk per node, so that the passes draw them as they draw
// any cloud.

#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <utility>

#include "passes/pass_one_params.h"
#include "passes/seen_points.h"
#include "renderer_impl.h"

namespace pbpr {

LodView Renderer::Impl::streamView(const Camera& camera, const EibprSettings& settings,
                                   const PointLod& chunks,
                                   const std::vector<glm::vec3>& positions) const {
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  Camera c = local(camera);
  if (!(camera.nearPlane > 0.0f && camera.farPlane > camera.nearPlane))
    c = clipPlanesForChunksInView(c, sphere, chunks, positions, aspect);
  const SeenPoints seen =
      planningView(c, settings.width, settings.height, sphere, samplingInterval, chunks, positions);
  return planPassOne(settings, c, sphere, samplingInterval, chunks, &seen).params.lodView;
}

void Renderer::Impl::followStream(const Camera& camera, const EibprSettings& settings) {
  if (!stream) return;
  settings.validate();
  camera.validate(sphere.radius);
  StreamedCloud::Impl& st = *stream;
  const bool wait = st.options.waitForNodes;
  // Where the current round's nodes are: the root alone (a waiting frame's
  // start), what the renderer holds, or `next`.
  const PointCloud* h = wait ? &streamRoot.host : &host;
  const PointLod* l = wait ? &streamRoot.lod : &lod;
  const std::vector<std::uint32_t>* s = wait ? &streamRoot.shown : &streamShown;
  StreamedNodes next;
  for (int round = 0; round < (wait ? kStreamRounds : 1); ++round) {
    const stream::NodeSelection selection =
        st.select(streamView(camera, settings, *l, h->positions));
    if (!wait) {
      // Only the nodes in memory: drawn again when one more is in.
      std::vector<std::uint32_t> resident;
      const auto nodes = st.cache->get(selection.nodes, false);
      for (std::size_t k = 0; k < nodes.size(); ++k)
        if (nodes[k]) resident.push_back(selection.nodes[k]);
      if (resident == *s) break;
    } else if (selection.nodes == *s) {
      break;
    } else if (selection.nodes == streamShown) {
      h = &host;
      l = &lod;
      s = &streamShown;
      continue;
    }
    st.assemble(selection, wait, next.host, next.lod, next.shown);
    h = &next.host;
    l = &next.lod;
    s = &next.shown;
  }
  if (s == &streamShown) return;
  if (s == &streamRoot.shown) next = streamRoot;
  context.makeCurrent();
  cloud.reset();
  host = std::move(next.host);
  lod = std::move(next.lod);
  streamShown = std::move(next.shown);
  st.reserveFrameCopies(host.size());
  cloud.emplace(host);
  attributes.reset(host);
}

void Renderer::setStreamedCloud(const std::shared_ptr<StreamedCloud>& streamed) {
  if (!streamed || !streamed->impl_) throw Error("setStreamedCloud: no cloud");
  Impl& s = *impl_;
  StreamedCloud::Impl& st = *streamed->impl_;
  s.context.makeCurrent();
  s.cloud.reset();
  s.stream = streamed->impl_;
  s.bounds = st.bounds;
  s.sphere = st.sphere;
  s.framing = st.framing;
  s.framingOutline = st.framingOutline;
  s.origin = st.source->origin();
  s.samplingInterval = st.samplingInterval;
  s.up = s.detectedUp = UpAxis::PosY;
  s.splatScene.reset();
  s.anchors = StrokeAnchors(PointCloud(st.anchorPool));
  stream::NodeSelection root;
  root.nodes = {0};
  st.assemble(root, true, s.streamRoot.host, s.streamRoot.lod, s.streamRoot.shown);
  s.host = s.streamRoot.host;
  s.lod = s.streamRoot.lod;
  s.streamShown = s.streamRoot.shown;
  s.cloud.emplace(s.host);
  s.attributes.reset(s.host);
}

}  // namespace pbpr
