!!ARBfp1.0
# Blinn-Phong with a gloss map, parallax offset and a 3D attenuation texture,
# on the tutorial's texture units: 0 normal, 1 diffuse, 2 height, 3 gloss,
# 4 attenuation. Constants as in the tutorial: power 8, parallax 0.04 / -0.02.
PARAM power = {8, 0, 0, 0};
PARAM parallax = {0.04, -0.02, 0, 0};
TEMP toLight, toEye, len, uv, height, normal, diffuse, gloss, falloff, halfway, terms, color;

DP3 len.x, fragment.texcoord[2], fragment.texcoord[2];
RSQ len.x, len.x;
MUL toLight.xyz, fragment.texcoord[2], len.x;
DP3 len.x, fragment.texcoord[1], fragment.texcoord[1];
RSQ len.x, len.x;
MUL toEye.xyz, fragment.texcoord[1], len.x;

# Shift the texture coordinates toward the eye by the height under them.
TEX height, fragment.texcoord[0], texture[2], 2D;
MAD height.x, height.x, parallax.x, parallax.y;
MAD uv, height.x, toEye, fragment.texcoord[0];

# Falloff: the light vector in radius units, centered in the 3D texture.
MAD falloff, fragment.texcoord[2], fragment.texcoord[2].w, {0.5, 0.5, 0.5, 0};
TEX falloff, falloff, texture[4], 3D;

TEX normal, uv, texture[0], 2D;
MAD normal.xyz, normal, 2, -1;
DP3 len.x, normal, normal;
RSQ len.x, len.x;
MUL normal.xyz, normal, len.x;

ADD halfway.xyz, toLight, toEye;
DP3 len.x, halfway, halfway;
RSQ len.x, len.x;
MUL halfway.xyz, halfway, len.x;

# A light behind the surface (by the interpolated normal, toLight.z, or by the
# bumped one) lights none of it, as in the engine's programs: without the gate
# a light under a glossy floor would put a highlight on its top.
DP3 terms.x, normal, toLight;
SLT terms.z, 0, toLight.z;
SLT terms.w, 0, terms.x;
MUL terms.w, terms.w, terms.z;
MUL terms.x, terms.x, terms.w;
DP3 terms.y, normal, halfway;
MAX terms.y, terms.y, 0;
POW terms.y, terms.y, power.x;
MUL terms.y, terms.y, terms.w;

TEX diffuse, uv, texture[1], 2D;
TEX gloss, uv, texture[3], 2D;
MUL color.xyz, diffuse, terms.x;
MAD color.xyz, gloss, terms.y, color;
MUL color.xyz, color, fragment.color;
MUL result.color.xyz, color, falloff.x;
MOV result.color.w, 1;
END
