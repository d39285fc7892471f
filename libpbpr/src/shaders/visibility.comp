// Visibility, compute path: nearest eye depth per buffer pixel by atomicMin
// on the depth's float bits (positive floats order like their bits), and
// the number of points per pixel, whose maximum sets the moments' scale.
// Only counts that reach a power of two update the one global maximum (a
// single address every thread would otherwise fight over), so maxCount is
// within a factor 2 below the true maximum: the readers double it.
void main() {
  uint i;
  if (!selectedPoint(i)) return;
  vec3 eye;
  int pixel;
  if (!projectPoint(i, eye, pixel)) return;
  atomicMin(depths[pixel], floatBitsToUint(-eye.z));
  uint after = atomicAdd(counts[pixel], 1u) + 1u;
  if (after == 1u) atomicAdd(coveredPixels, 1u);
  if ((after & (after - 1u)) == 0u) atomicMax(maxCount, after);
}
