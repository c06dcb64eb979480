// What the vertex shaders hand the shading views (shading.frag) beside draw_attributes.glsl,
// compiled in only with -DMORPH_SHADING_VIEWS, so the lit pipelines' interface is unchanged:
// the displacement |p_morphed - p_neutral| in object space (= |sum_k w_k d_k| for the
// position deltas) and whether the mesh has a TEXCOORD_0 at all.

layout(location = 5) out float outDisplacement;
layout(location = 6) flat out uint outHasTexcoord;

void writeShadingAttributes(vec3 morphedPosition, vec3 neutralPosition, bool hasTexcoord) {
    outDisplacement = length(morphedPosition - neutralPosition);
    outHasTexcoord = hasTexcoord ? 1u : 0u;
}
