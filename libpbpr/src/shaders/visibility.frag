in float vDepth;
layout(location = 0) out float outDepth;  // linear eye depth; 0 = empty
void main() { outDepth = vDepth; }
