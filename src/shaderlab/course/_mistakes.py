"""Known mistakes: the reference solution with one thing done wrong, as text edits. Pure data.

Each :class:`Mistake` is a technique's reference shaders (what plain ``shaderlab init`` writes)
with a few exact text replacements, or the assignment's untouched starter. ``shaderlab init
--exercise`` renders each from the technique's views into ``references/mistakes/``; ``shaderlab
grade`` names the mistake whose pictures a failing render matches as the likely cause. Adding a
known mistake is adding a row. Every edit must find its text in the reference shader: a test
applies them all, so a change to a built-in shader that breaks a row is caught.
"""

from __future__ import annotations

from dataclasses import dataclass

from shaderlab.errors import ShaderlabError

__all__ = ["MISTAKES", "MISTAKES_DIR", "Edit", "Mistake", "apply_edits", "mistakes_of"]

#: The folder, inside ``references/``, of the known mistakes' pictures.
MISTAKES_DIR = "mistakes"


@dataclass(frozen=True)
class Edit:
    """Replace ``old`` (which must occur in the file) by ``new`` in ``file`` (``phong.frag``...)."""

    file: str
    old: str
    new: str


@dataclass(frozen=True)
class Mistake:
    """``technique`` done wrong one way: ``cause`` says what, in the words a FAIL prints."""

    technique: str
    key: str
    cause: str
    edits: tuple[Edit, ...] = ()
    starter: bool = False  # the assignment's starter, TODOs not done, instead of edits

    def file(self, view: str) -> str:
        """This mistake's picture of ``view`` in ``references/mistakes/``."""
        return f"{view}--{self.key}.png"


_PHONG_CALL = "phong(emissive_colour, ambient_colour, kd, ks, shininess_value, n, L, V)"
_NM_NORMAL = "vec3 n = normalize((normal_model_to_world * vec4(model_n, 0.0)).xyz);"
_NM_MAP = "model_n = tbn * decode_normal(texture(normals_texture, fs_in.texcoord).rgb);"
_SKY_LOOKUP = "texture(cube_map, normalize(direction))"
_VS_NORMAL = "(normal_model_to_world * vec4(normal, 0.0)).xyz"
_REFLECT = "pow(max(dot(reflect(-L, n), V), 0.0), shininess_value)"


def _specular(term: str) -> Edit:
    """The phong call written out in phong.frag with ``term`` (in terms of n, L, V) as its specular
    factor: the way a student writes the model, and an edit of the technique's own file (the
    included lighting.glsl is shared with normal mapping)."""
    return Edit("phong.frag", _PHONG_CALL, f"emissive_colour + ambient_colour + kd * lambert(n, L) + ks * {term}")


def _both(file: str, pairs: tuple[tuple[str, str], ...]) -> tuple[Edit, ...]:
    return tuple(Edit(file, old, new) for old, new in pairs)


MISTAKES: tuple[Mistake, ...] = (
    Mistake("phong", "starter", "the TODOs are not done yet: this is the starter's placeholder", starter=True),
    Mistake("phong", "inverted_normal",
            "the normal points inwards (n negated): lit where it should be dark, and the other way round",
            (Edit("phong.frag", "vec3 n = normalize(fs_in.world_normal);", "vec3 n = -normalize(fs_in.world_normal);"),)),
    Mistake("phong", "reversed_light",
            "the light vector points from the light to the surface; L = normalize(light_position - position)",
            (Edit("phong.frag", "normalize(light_position - fs_in.world_position)",
                  "normalize(fs_in.world_position - light_position)"),)),
    Mistake("phong", "missing_specular", "the specular term is missing: no highlight (ks * max(r . V, 0)^shininess)",
            (Edit("phong.frag", _PHONG_CALL, _PHONG_CALL.replace("kd, ks,", "kd, vec3(0.0),")),)),
    Mistake("phong", "missing_diffuse", "the diffuse term is missing (kd * max(n . L, 0))",
            (Edit("phong.frag", _PHONG_CALL, _PHONG_CALL.replace("kd, ks,", "vec3(0.0), ks,")),)),
    Mistake("phong", "missing_ambient", "the ambient term is missing: the unlit side is black",
            (Edit("phong.frag", _PHONG_CALL, _PHONG_CALL.replace("ambient_colour,", "vec3(0.0),")),)),
    Mistake("phong", "model_space_normal",
            "no normal matrix: the normal is left in model space; take it to world space with "
            "normal_model_to_world (the model matrix's inverse transpose), w = 0",
            (Edit("phong.vert", _VS_NORMAL, "normal"),)),
    Mistake("phong", "model_matrix_normal",
            "the normal goes through the model matrix, not its inverse transpose: a non-uniform scale "
            "tilts it off the surface (use normal_model_to_world)",
            (Edit("phong.vert", _VS_NORMAL, "(vertex_model_to_world * vec4(normal, 0.0)).xyz"),)),
    Mistake("phong", "normal_as_point",
            "the normal is transformed as a point (w = 1) by the model matrix: it picks up the translation; "
            "a direction has w = 0, and a normal takes the inverse transpose (normal_model_to_world)",
            (Edit("phong.vert", _VS_NORMAL, "(vertex_model_to_world * vec4(normal, 1.0)).xyz"),)),
    Mistake("phong", "not_normalized",
            "the interpolated normal is not normalized in the fragment shader: between vertices it is "
            "shorter than 1 (and the normal matrix changes its length)",
            (Edit("phong.frag", "vec3 n = normalize(fs_in.world_normal);", "vec3 n = fs_in.world_normal;"),)),
    Mistake("phong", "reversed_reflection",
            "the highlight is on the wrong side: r = reflect(-L, n) (reflect takes the direction from the light) "
            "and V = normalize(camera_position - position); one of the two is reversed",
            (_specular(_REFLECT.replace("reflect(-L, n)", "reflect(L, n)")),)),
    Mistake("phong", "specular_no_max",
            "the specular cosine is not clamped: pow of a negative dot(r, V) is undefined (black here); "
            "write pow(max(dot(r, V), 0.0), shininess)",
            (_specular(_REFLECT.replace("max(dot(reflect(-L, n), V), 0.0)", "dot(reflect(-L, n), V)")),)),
    Mistake("phong", "shininess_multiplied",
            "the shininess multiplies the specular cosine; it is the exponent: pow(max(dot(r, V), 0.0), shininess)",
            (_specular("max(dot(reflect(-L, n), V), 0.0) * shininess_value"),)),
    Mistake("phong", "blinn_phong",
            "Blinn-Phong (the half vector, dot(n, normalize(L + V))) instead of Phong's dot(reflect(-L, n), V)",
            (_specular("pow(max(dot(n, normalize(L + V)), 0.0), shininess_value)"),)),
    Mistake("phong", "gamma_on_output",
            "a gamma curve is applied to the output colour: write the lit colour as it is",
            (Edit("phong.frag", "frag_color = vec4(colour, 1.0);", "frag_color = vec4(pow(colour, vec3(1.0 / 2.2)), 1.0);"),)),
    Mistake("skybox", "starter", "the TODOs are not done yet: this is the starter's placeholder", starter=True),
    Mistake("skybox", "mirrored_x", "the sky is mirrored left to right: the direction's x is negated",
            (Edit("skybox.frag", _SKY_LOOKUP, "texture(cube_map, normalize(direction * vec3(-1.0, 1.0, 1.0)))"),)),
    Mistake("skybox", "flipped_y", "the sky is upside down: the direction's y is negated",
            (Edit("skybox.frag", _SKY_LOOKUP, "texture(cube_map, normalize(direction * vec3(1.0, -1.0, 1.0)))"),)),
    Mistake("skybox", "flipped_z", "front and back of the sky are swapped: the direction's z is negated "
                                   "(a left-handed cube-map convention)",
            (Edit("skybox.frag", _SKY_LOOKUP, "texture(cube_map, normalize(direction * vec3(1.0, 1.0, -1.0)))"),)),
    Mistake("skybox", "flipped_top_face", "a flipped cube-map face: the top face (posy) is upside down",
            _both("skybox.frag", (
                ("void main()", "vec3 flip_top(vec3 d) { return d.y > abs(d.x) && d.y > abs(d.z) ? d * vec3(1.0, 1.0, -1.0) : d; }\n"
                                "void main()"),
                (_SKY_LOOKUP, "texture(cube_map, flip_top(normalize(direction)))"),
            ))),
    Mistake("skybox", "negated_direction",
            "the sky is seen through its centre: the lookup direction is negated (use the direction from the "
            "centre, the model-space position)",
            (Edit("skybox.frag", _SKY_LOOKUP, "texture(cube_map, normalize(-direction))"),)),
    Mistake("normal_mapping", "starter", "the TODOs are not done yet: this is the starter's placeholder", starter=True),
    Mistake("normal_mapping", "inverted_normal", "the normal points inwards (n negated)",
            (Edit("normal_mapping.frag", _NM_NORMAL, _NM_NORMAL.replace("vec3 n = normalize", "vec3 n = -normalize")),)),
    Mistake("normal_mapping", "not_decoded",
            "the normal map's texel is used as it is: map its rgb in [0, 1] to a normal in [-1, 1] (2 rgb - 1)",
            (Edit("normal_mapping.frag", _NM_MAP, "model_n = tbn * texture(normals_texture, fs_in.texcoord).rgb;"),)),
    Mistake("normal_mapping", "mirrored_binormal",
            "a mirrored normal: the binormal (the map's green axis) has the wrong sign, so bumps are lit from "
            "the wrong side",
            (Edit("normal_mapping.frag", "tbn_basis(fs_in.model_tangent, fs_in.model_binormal, model_n)",
                  "tbn_basis(fs_in.model_tangent, -fs_in.model_binormal, model_n)"),)),
    Mistake("normal_mapping", "no_tbn",
            "the map's tangent-space normal is used without the TBN matrix: take it through mat3(T, B, N)",
            (Edit("normal_mapping.frag", _NM_MAP, "model_n = decode_normal(texture(normals_texture, fs_in.texcoord).rgb);"),)),
    Mistake("normal_mapping", "tbn_swapped",
            "the TBN columns are swapped: mat3(T, B, N), tangent first (the map's red axis), binormal second",
            (Edit("normal_mapping.frag", "tbn_basis(fs_in.model_tangent, fs_in.model_binormal, model_n)",
                  "tbn_basis(fs_in.model_binormal, fs_in.model_tangent, model_n)"),)),
    Mistake("normal_mapping", "tbn_transposed",
            "the TBN matrix is transposed: tbn * n takes the map's normal to model space, transpose(tbn) the other way",
            (Edit("normal_mapping.frag", _NM_MAP, _NM_MAP.replace("tbn *", "transpose(tbn) *")),)),
    Mistake("normal_mapping", "model_space_normal",
            "no normal matrix: the mapped normal is left in model space; take it to world space with "
            "normal_model_to_world, w = 0",
            (Edit("normal_mapping.frag", _NM_NORMAL, "vec3 n = normalize(model_n);"),)),
    Mistake("normal_mapping", "ignores_toggle", "use_normal_mapping is ignored: the map is applied when it is off too",
            (Edit("normal_mapping.frag", "if (use_normal_mapping != 0 && has_normals_texture != 0)",
                  "if (has_normals_texture != 0)"),)),
    Mistake("normal_mapping", "missing_specular", "the specular term is missing (ks * max(r . V, 0)^shininess)",
            (Edit("normal_mapping.frag", _PHONG_CALL, _PHONG_CALL.replace("kd, ks,", "kd, vec3(0.0),")),)),
)


def mistakes_of(technique: str) -> list[Mistake]:
    """The known mistakes of ``technique``, in table order."""
    return [m for m in MISTAKES if m.technique == technique]


def apply_edits(mistake: Mistake, files: dict[str, str]) -> dict[str, str]:
    """``files`` (name -> text: ``phong.frag``...) with ``mistake``'s edits made; raises when one
    finds no text to replace (the table no longer fits the reference shaders)."""
    out = dict(files)
    for edit in mistake.edits:
        text = out.get(edit.file)
        if text is None or edit.old not in text:
            raise ShaderlabError(f"known mistake '{mistake.technique}/{mistake.key}': {edit.file} has no text "
                                 f"{edit.old!r} to change; the table in shaderlab/course/_mistakes.py needs mending")
        out[edit.file] = text.replace(edit.old, edit.new)
    return out
