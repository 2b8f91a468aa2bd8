#version 460
// One triangle that covers the whole viewport, generated from gl_VertexIndex (no vertex buffer):
// draw with vkCmdDraw(cmd, 3, 1, 0, 0) and a pipeline with no vertex input. Vertices are at clip-space
// (-1,-1), (3,-1), (-1,3); the part outside [-1,1] is clipped, and unlike a two-triangle quad there is
// no diagonal seam where fragment quads are shaded twice. The winding is clockwise in Vulkan's
// framebuffer space (y down), so use VK_CULL_MODE_NONE or VK_FRONT_FACE_CLOCKWISE.
//
// out_uv is (0,0) at the top-left corner of the viewport and (1,1) at the bottom-right, matching
// Vulkan's texture coordinates, so `texture(src, out_uv)` samples the source image unflipped.

layout(location = 0) out vec2 out_uv;

void main() {
    // Vertex 0 -> (0,0), 1 -> (2,0), 2 -> (0,2).
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    out_uv = uv;
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
