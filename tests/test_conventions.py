"""Shaders written in other frameworks' conventions render right, unchanged.

Each family's pair below is written here in that family's style (its uniform and input names,
its space for lighting: world space, eye space), and every one computes the same Lambert picture:
colour x (0.1 x light colour + max(n . l, 0) x light colour). So one numpy ray cast is the
expected image for all of them, and a wrong matrix (view for model, a normal matrix in the wrong
space) or an input read from the wrong array changes the picture. The scene files name only the
files, the light, the material and the textures, as a user would.

Tolerance: inside the silhouette (rays within 97% of the radius), every channel within 4 levels
of the analytic value and the mean under 0.6: 8-bit rounding and the 96 x 48 tessellation with
interpolated normals. The silhouette itself matches the ray cast except within 2 pixels of its edge.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.conventions import SAMPLER_ALIASES, UNIFORM_CONVENTIONS, attribute_array, conventions_table
from shaderlab.render import render_image
from shaderlab.scene import Camera, load_scene

from helpers.images import assert_close
from helpers.scenes import camera_rays, ray_sphere, to_u8

SIZE = (96, 96)
LIGHT = (-2.0, 3.0, 4.0)
LIGHT_COLOUR = (1.0, 0.9, 0.8)
COLOUR = (0.8, 0.4, 0.2)  # 204, 102, 51 of 255: a texture of it samples to exactly this

FAMILIES: dict[str, tuple[str, str]] = {
    "learnopengl": ("""
        #version 330 core
        layout (location = 0) in vec3 aPos;
        layout (location = 1) in vec3 aNormal;
        out vec3 FragPos;
        out vec3 Normal;
        uniform mat4 model;
        uniform mat4 view;
        uniform mat4 projection;
        void main()
        {
            FragPos = vec3(model * vec4(aPos, 1.0));
            Normal = mat3(transpose(inverse(model))) * aNormal;
            gl_Position = projection * view * vec4(FragPos, 1.0);
        }
        """, """
        #version 330 core
        out vec4 FragColor;
        in vec3 Normal;
        in vec3 FragPos;
        uniform vec3 lightPos;
        uniform vec3 lightColor;
        uniform vec3 objectColor;
        void main()
        {
            vec3 ambient = 0.1 * lightColor;
            vec3 norm = normalize(Normal);
            vec3 lightDir = normalize(lightPos - FragPos);
            float diff = max(dot(norm, lightDir), 0.0);
            FragColor = vec4((ambient + diff * lightColor) * objectColor, 1.0);
        }
        """),
    # LearnOpenGL's "Materials" and "Lighting maps" chapters: structs, and a diffuse map sampled
    # through material.diffuse with texture coordinates declared at another location than ours.
    "learnopengl-structs": ("""
        #version 330 core
        layout (location = 0) in vec3 aPos;
        layout (location = 1) in vec3 aNormal;
        layout (location = 2) in vec2 aTexCoords;
        out vec3 FragPos;
        out vec3 Normal;
        out vec2 TexCoords;
        uniform mat4 model;
        uniform mat4 view;
        uniform mat4 projection;
        void main()
        {
            FragPos = vec3(model * vec4(aPos, 1.0));
            Normal = mat3(transpose(inverse(model))) * aNormal;
            TexCoords = aTexCoords;
            gl_Position = projection * view * vec4(FragPos, 1.0);
        }
        """, """
        #version 330 core
        out vec4 FragColor;
        struct Material { sampler2D diffuse; float shininess; };
        struct Light { vec3 position; vec3 ambient; vec3 diffuse; vec3 specular; };
        in vec3 FragPos;
        in vec3 Normal;
        in vec2 TexCoords;
        uniform Material material;
        uniform Light light;
        void main()
        {
            vec3 colour = texture(material.diffuse, TexCoords).rgb;
            vec3 ambient = light.ambient * colour;
            vec3 norm = normalize(Normal);
            vec3 lightDir = normalize(light.position - FragPos);
            float diff = max(dot(norm, lightDir), 0.0);
            FragColor = vec4(ambient + light.diffuse * diff * colour + 0.0 * material.shininess, 1.0);
        }
        """),
    # opengl-tutorial.org's tutorial 8: lighting in camera space, UVs at location 1 and normals at
    # location 2 (the course has texcoords at 2 and normals at 1: the names decide).
    "opengl-tutorial": ("""
        #version 330 core
        layout(location = 0) in vec3 vertexPosition_modelspace;
        layout(location = 1) in vec2 vertexUV;
        layout(location = 2) in vec3 vertexNormal_modelspace;
        out vec2 UV;
        out vec3 Position_worldspace;
        out vec3 Normal_cameraspace;
        out vec3 EyeDirection_cameraspace;
        out vec3 LightDirection_cameraspace;
        uniform mat4 MVP;
        uniform mat4 V;
        uniform mat4 M;
        uniform vec3 LightPosition_worldspace;
        void main(){
            gl_Position = MVP * vec4(vertexPosition_modelspace, 1);
            Position_worldspace = (M * vec4(vertexPosition_modelspace, 1)).xyz;
            vec3 vertexPosition_cameraspace = (V * M * vec4(vertexPosition_modelspace, 1)).xyz;
            EyeDirection_cameraspace = vec3(0, 0, 0) - vertexPosition_cameraspace;
            vec3 LightPosition_cameraspace = (V * vec4(LightPosition_worldspace, 1)).xyz;
            LightDirection_cameraspace = LightPosition_cameraspace + EyeDirection_cameraspace;
            Normal_cameraspace = (V * M * vec4(vertexNormal_modelspace, 0)).xyz;
            UV = vertexUV;
        }
        """, """
        #version 330 core
        in vec2 UV;
        in vec3 Position_worldspace;
        in vec3 Normal_cameraspace;
        in vec3 EyeDirection_cameraspace;
        in vec3 LightDirection_cameraspace;
        out vec3 color;
        uniform sampler2D myTextureSampler;
        uniform vec3 LightColor;
        void main(){
            vec3 MaterialDiffuseColor = texture(myTextureSampler, UV).rgb;
            vec3 n = normalize(Normal_cameraspace);
            vec3 l = normalize(LightDirection_cameraspace);
            float cosTheta = clamp(dot(n, l), 0, 1);
            color = MaterialDiffuseColor * (0.1 * LightColor + LightColor * cosTheta);
        }
        """),
    # Anton Gerdelan's tutorials: inputs without locations, eye-space lighting.
    "gerdelan": ("""
        #version 410
        in vec3 vertex_position;
        in vec3 vertex_normal;
        uniform mat4 model_mat, view_mat, proj_mat;
        out vec3 position_eye, normal_eye;
        void main() {
            position_eye = vec3(view_mat * model_mat * vec4(vertex_position, 1.0));
            normal_eye = vec3(view_mat * model_mat * vec4(vertex_normal, 0.0));
            gl_Position = proj_mat * vec4(position_eye, 1.0);
        }
        """, """
        #version 410
        in vec3 position_eye, normal_eye;
        uniform mat4 view_mat;
        uniform vec3 light_position_world;
        uniform vec3 light_colour;
        uniform vec3 diffuse_colour;
        out vec4 fragment_colour;
        void main() {
            vec3 light_position_eye = vec3(view_mat * vec4(light_position_world, 1.0));
            vec3 direction_to_light_eye = normalize(light_position_eye - position_eye);
            float dot_prod = max(dot(direction_to_light_eye, normalize(normal_eye)), 0.0);
            fragment_colour = vec4(diffuse_colour * (0.1 * light_colour + dot_prod * light_colour), 1.0);
        }
        """),
    # three.js ShaderMaterial names (declared, as a RawShaderMaterial does): view-space normals
    # through the mat3 normalMatrix.
    "threejs": ("""
        #version 410
        in vec3 position;
        in vec3 normal;
        uniform mat4 modelViewMatrix;
        uniform mat4 projectionMatrix;
        uniform mat3 normalMatrix;
        out vec3 vNormal;
        out vec3 vViewPosition;
        void main() {
            vec4 mvPosition = modelViewMatrix * vec4(position, 1.0);
            vViewPosition = mvPosition.xyz;
            vNormal = normalMatrix * normal;
            gl_Position = projectionMatrix * mvPosition;
        }
        """, """
        #version 410
        in vec3 vNormal;
        in vec3 vViewPosition;
        uniform mat4 viewMatrix;
        uniform vec3 cameraPosition;
        uniform vec3 lightPos;
        uniform vec3 lightColor;
        uniform vec3 objectColor;
        out vec4 outColor;
        void main() {
            vec3 lightView = (viewMatrix * vec4(lightPos, 1.0)).xyz;
            float d = max(dot(normalize(vNormal), normalize(lightView - vViewPosition)), 0.0);
            outColor = vec4(objectColor * (0.1 * lightColor + d * lightColor) + 0.0 * cameraPosition, 1.0);
        }
        """),
    # glslViewer's names; the position read as a vec4 (w must come out 1).
    "glslviewer": ("""
        #version 410
        in vec4 a_position;
        in vec3 a_normal;
        uniform mat4 u_modelViewProjectionMatrix;
        uniform mat4 u_modelMatrix;
        uniform mat3 u_normalMatrix;
        out vec3 v_position;
        out vec3 v_normal;
        void main() {
            v_position = (u_modelMatrix * a_position).xyz;
            v_normal = u_normalMatrix * a_normal;
            gl_Position = u_modelViewProjectionMatrix * a_position;
        }
        """, """
        #version 410
        in vec3 v_position;
        in vec3 v_normal;
        uniform vec3 u_light;
        uniform vec3 u_lightColor;
        uniform sampler2D texture_diffuse1;
        out vec4 fragColor;
        void main() {
            vec3 colour = texture(texture_diffuse1, vec2(0.5)).rgb;
            float d = max(dot(normalize(v_normal), normalize(u_light - v_position)), 0.0);
            fragColor = vec4(colour * (0.1 * u_lightColor + d * u_lightColor), 1.0);
        }
        """),
}


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text).lstrip())
    return path


def _solid_texture(folder: Path) -> Path:
    path = folder / "solid.png"
    Image.new("RGB", (4, 4), tuple(round(c * 255) for c in COLOUR)).save(path)
    return path


def _scene(folder: Path, vertex: str, fragment: str, node_extra: str = "", top: str = "") -> Path:
    _solid_texture(folder)
    scene = folder / "scene.toml"
    scene.write_text(textwrap.dedent(f"""
        {top}
        [camera]
        position = [0.0, 0.0, 4.0]
        fov_y = 45.0

        [light]
        position = {list(LIGHT)}
        colour = {list(LIGHT_COLOUR)}
        ambient = {[0.1 * c for c in LIGHT_COLOUR]}
        diffuse = {list(LIGHT_COLOUR)}

        [render]
        size = {list(SIZE)}
        background = [0.0, 0.0, 0.0]

        [programs.mine]
        vertex = "{vertex}"
        fragment = "{fragment}"

        [textures.solid]
        file = "solid.png"

        [[nodes]]
        name = "ball"
        shape = {{ type = "sphere", radius = 1.0, longitude_splits = 96, latitude_splits = 48 }}
        program = "mine"
        material = {{ diffuse = {list(COLOUR)}, ambient = {list(COLOUR)} }}
        {node_extra}
        """))
    return scene


def _expected() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    camera = Camera(position=(0.0, 0.0, 4.0))
    rays = camera_rays(camera, SIZE)
    points, inside = ray_sphere(camera.position, rays, 1.0)
    n = points / np.linalg.norm(points, axis=-1, keepdims=True)
    light = np.asarray(LIGHT) - points
    light /= np.linalg.norm(light, axis=-1, keepdims=True)
    diff = np.clip(np.sum(n * light, axis=-1), 0.0, None)[..., None]
    colour = np.asarray(COLOUR) * (0.1 * np.asarray(LIGHT_COLOUR) + diff * np.asarray(LIGHT_COLOUR))
    image = np.where(inside[..., None], to_u8(colour), 0).astype(np.uint8)
    # Distance of each ray from the centre, for the silhouette's edge band.
    origin = np.asarray(camera.position)
    t = -(rays @ origin)
    closest = np.linalg.norm(origin + rays * t[..., None], axis=-1)
    return image, inside, closest


def _render(scene_path: Path) -> tuple[np.ndarray, list[str]]:
    warnings: list[str] = []
    pixels = render_image(load_scene(scene_path), report=warnings.append)
    return pixels, warnings


pytestmark = pytest.mark.gpu


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_each_family_renders_right_unchanged(family: str, tmp_path: Path, ctx) -> None:
    vertex, fragment = FAMILIES[family]
    _write(tmp_path, "shader.vert", vertex)
    _write(tmp_path, "shader.frag", fragment)
    textures = {
        "learnopengl-structs": 'textures = { diffuse_texture = "solid" }',
        "opengl-tutorial": 'textures = { myTextureSampler = "solid" }',
        "glslviewer": 'textures = { diffuse_texture = "solid" }',
    }.get(family, "")
    pixels, warnings = _render(_scene(tmp_path, "shader.vert", "shader.frag", textures))
    assert warnings == []  # a clean scene is quiet
    expected, inside, closest = _expected()
    covered = pixels.max(axis=-1) > 0
    edge = np.abs(closest - 1.0) < 2 * (2 * 4.0 * np.tan(np.radians(22.5)) / SIZE[1])
    assert not np.any((covered != inside) & ~edge), f"{family}: silhouette differs from the ray cast"
    assert_close(f"conventions_{family}", pixels, expected, atol=4, mean_atol=0.6, mask=closest < 0.97)
    lit = pixels[inside].astype(np.float64).sum(axis=-1)
    assert lit.std() > 40.0  # shaded, not flat


def test_tutorial_file_names_load_as_programs(tmp_path: Path, ctx) -> None:
    vertex, fragment = FAMILIES["opengl-tutorial"]
    _write(tmp_path, "StandardShading.vertexshader", vertex)
    _write(tmp_path, "StandardShading.fragmentshader", fragment)
    scene = _scene(tmp_path, "StandardShading.vertexshader", "StandardShading.fragmentshader",
                   'textures = { myTextureSampler = "solid" }')
    pixels, warnings = _render(scene)
    assert warnings == [] and pixels.max() > 0


# -- the table ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name, array", [
    ("aPos", 0), ("aNormal", 1), ("aTexCoords", 2), ("aTangent", 3), ("aBitangent", 4),
    ("vertexPosition_modelspace", 0), ("vertexUV", 2), ("vertexNormal_modelspace", 1),
    ("vp", 0), ("vn", 1), ("vt", 2), ("a_position", 0), ("a_normal", 1), ("a_texcoord", 2),
    ("in_Position", 0), ("inNormal", 1), ("position", 0), ("uv", 2), ("vertex", 0), ("binormal", 4),
    ("vertex_position", 0), ("texcoord", 2), ("aColor", None), ("weights", None),
    ("aVertexPosition", 0), ("aVertexNormal", 1), ("aTextureCoord", 2), ("vertex_points", 0),
    ("vertexTangent_modelspace", 3), ("vertexBitangent_modelspace", 4),
])
def test_attribute_names(name: str, array: int | None) -> None:
    assert attribute_array(name) == array


def test_every_name_the_issue_lists_is_in_the_table() -> None:
    names = {row.name for row in UNIFORM_CONVENTIONS}
    listed = ("model view projection M V P MV MVP model_mat view_mat proj_mat projection_mat modelMatrix viewMatrix "
              "projectionMatrix modelViewMatrix normalMatrix u_modelMatrix u_viewMatrix u_projectionMatrix "
              "u_modelViewProjectionMatrix u_normalMatrix viewPos cameraPos cameraPosition eye u_camera lightPos "
              "LightPosition_worldspace u_light lightColor light_colour u_lightColor light.position light.ambient "
              "light.diffuse light.specular objectColor material.ambient material.diffuse material.specular "
              "material.shininess time elapsed_time elapsed_time_s u_time iTime u_resolution iResolution")
    assert set(listed.split()) <= names
    assert {"texture_diffuse1", "texture_specular1", "texture_normal1", "material.diffuse",
            "material.specular"} <= set(SAMPLER_ALIASES)
    table = conventions_table()
    assert "| model to world | mat4 or mat3 |" in table and "`iTime`" in table


def test_the_conventions_page_prints_the_table() -> None:
    page = (Path(__file__).parents[1] / "docs" / "conventions.md").read_text()
    assert "## The tutorials' names" in page
    assert conventions_table() in page, (
        "docs/conventions.md's table is stale: paste shaderlab.conventions.conventions_table()")


def test_mat3_and_mat4_of_one_name_both_work(tmp_path: Path, ctx) -> None:
    """``view`` as a mat3 is the upper-left 3x3 of the view matrix (the skybox idiom)."""
    _write(tmp_path, "a.vert", """
        #version 410
        layout(location = 0) in vec3 aPos;
        uniform mat4 model; uniform mat3 view; uniform mat4 projection;
        out vec3 n;
        void main() { n = aPos; gl_Position = projection * vec4(view * (model * vec4(aPos, 1.0)).xyz - vec3(0, 0, 4), 1.0); }
        """)
    _write(tmp_path, "a.frag", "#version 410\nin vec3 n; out vec4 c; void main() { c = vec4(1.0); }\n")
    pixels, warnings = _render(_scene(tmp_path, "a.vert", "a.frag"))
    _, inside, closest = _expected()
    assert warnings == []
    covered = pixels.max(axis=-1) > 0
    assert not np.any((covered != inside) & (np.abs(closest - 1.0) > 0.07))


# -- blocks, arrays, structs from scene files ---------------------------------------------------


def test_std140_block_is_filled_from_the_table_and_the_scene(tmp_path: Path, ctx) -> None:
    _write(tmp_path, "b.vert", """
        #version 410
        layout(location = 0) in vec3 aPos;
        layout(std140) uniform Matrices { mat4 projection; mat4 view; };
        uniform mat4 model;
        void main() { gl_Position = projection * view * model * vec4(aPos, 1.0); }
        """)
    _write(tmp_path, "b.frag", """
        #version 410
        layout(std140) uniform Look { vec3 tint; float gain; vec2 pad; vec3 steps[2]; };
        out vec4 c;
        void main() { c = vec4(tint * gain + steps[1] + pad.x * 0.0, 1.0); }
        """)
    scene = _scene(tmp_path, "b.vert", "b.frag",
                   "uniforms = { tint = [0.5, 0.25, 0.0], gain = 0.8, steps = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.6]] }")
    pixels, warnings = _render(scene)
    # A member nothing sets is a warning at the block, with a fix that loads.
    assert len(warnings) == 1 and f"{tmp_path / 'b.frag'}:2: warning: program 'mine': uniform block 'Look' member " \
        "'pad' (vec2) is never set" in warnings[0] and "uniforms = { pad = [0.0, 0.0] }" in warnings[0], warnings
    _, inside, closest = _expected()
    centre = pixels[closest < 0.9]
    np.testing.assert_array_equal(np.unique(centre, axis=0), [[102, 51, 153]])  # (0.4, 0.2, 0.6) of 255


def test_uniform_arrays_and_structs_from_toml(tmp_path: Path, ctx) -> None:
    _write(tmp_path, "s.vert", """
        #version 410
        layout(location = 0) in vec3 aPos;
        uniform mat4 model, view, projection;
        void main() { gl_Position = projection * view * model * vec4(aPos, 1.0); }
        """)
    _write(tmp_path, "s.frag", """
        #version 410
        struct Tint { vec3 colour; float strength; };
        uniform Tint tint;
        uniform vec3 palette[3];
        struct Spot { vec3 colour; };
        uniform Spot spots[2];
        out vec4 c;
        void main() { c = vec4(tint.colour * tint.strength + palette[2] + spots[1].colour, 1.0); }
        """)
    extra = ('uniforms = { tint = { colour = [1.0, 0.0, 0.0], strength = 0.4 }, '
             'palette = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.2, 0.0]], '
             '"spots[1].colour" = [0.0, 0.0, 0.6], spots = [{ colour = [1.0, 1.0, 1.0] }] }')
    pixels, warnings = _render(_scene(tmp_path, "s.vert", "s.frag", extra))
    assert warnings == [], warnings
    _, inside, closest = _expected()
    np.testing.assert_array_equal(np.unique(pixels[closest < 0.9], axis=0), [[102, 51, 153]])


def test_struct_member_by_set_on_the_command_line(tmp_path: Path) -> None:
    _write(tmp_path, "s.vert", FAMILIES["learnopengl"][0])
    _write(tmp_path, "s.frag", """
        #version 330 core
        struct Tint { vec3 colour; };
        uniform Tint tint;
        out vec4 c;
        void main() { c = vec4(tint.colour, 1.0); }
        """)
    scene = _scene(tmp_path, "s.vert", "s.frag")
    out = tmp_path / "out.png"
    run = subprocess.run([sys.executable, "-m", "shaderlab", "render", str(scene), "-o", str(out),
                          "--set", "ball.tint.colour=[0.0, 1.0, 0.0]", "--werror"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    pixels = np.asarray(Image.open(out).convert("RGB"))
    assert tuple(pixels[SIZE[1] // 2, SIZE[0] // 2]) == (0, 255, 0)


def test_shared_blocks_and_instance_names(tmp_path: Path, ctx) -> None:
    """A block with no layout qualifier is ``shared``: laid out as std140 once the driver's size
    agrees; its members are set through the instance name (``light.position``) and by the node."""
    _write(tmp_path, "c.vert", """
        #version 410
        layout(location = 0) in vec3 aPos;
        uniform Camera { mat4 projection; mat4 view; } cam;
        uniform mat4 model;
        void main() { gl_Position = cam.projection * cam.view * model * vec4(aPos, 1.0); }
        """)
    _write(tmp_path, "c.frag", """
        #version 410
        uniform LightBlock { vec3 position; vec3 colour; float gain; } light;
        out vec4 c;
        void main() { c = vec4(light.colour * light.gain + 0.0 * light.position, 1.0); }
        """)
    pixels, warnings = _render(_scene(tmp_path, "c.vert", "c.frag", 'uniforms = { "light.colour" = [1.0, 0.5, 0.0], '
                                                                    '"LightBlock.gain" = 0.4 }'))
    assert warnings == []
    _, inside, closest = _expected()
    np.testing.assert_array_equal(np.unique(pixels[closest < 0.9], axis=0), [[102, 51, 0]])


def test_learnopengl_multiple_lights_take_the_scene_light_and_a_camera_flashlight(tmp_path: Path, ctx) -> None:
    _write(tmp_path, "m.vert", FAMILIES["learnopengl"][0])
    _write(tmp_path, "m.frag", """
        #version 330 core
        struct DirLight { vec3 direction; vec3 ambient; vec3 diffuse; vec3 specular; };
        struct SpotLight { vec3 position; vec3 direction; };
        uniform DirLight dirLight;
        uniform SpotLight spotLight;
        out vec4 FragColor;
        void main() { FragColor = vec4(-spotLight.direction * 0.5 + dirLight.diffuse * 0.0 + spotLight.position * 0.0, 1.0); }
        """)
    pixels, warnings = _render(_scene(tmp_path, "m.vert", "m.frag"))
    assert warnings == []
    assert tuple(pixels[SIZE[1] // 2, SIZE[0] // 2]) == (0, 0, 128)  # the camera looks down -z


def test_an_array_longer_than_the_driver_kept_but_as_declared_loads(tmp_path: Path, ctx) -> None:
    """The driver keeps only the elements a shader reads (lights[0..2] of 8): a scene giving all 8
    still works; 9 are an error naming the uniform."""
    from shaderlab.errors import UniformError

    _write(tmp_path, "a.vert", FAMILIES["learnopengl"][0])
    _write(tmp_path, "a.frag", """
        #version 330 core
        uniform vec3 lights[8];
        out vec4 c;
        void main() { c = vec4(lights[0] + lights[2], 1.0); }
        """)
    rows = [[0.0, 0.0, 0.0]] * 8
    rows[0], rows[2] = [0.4, 0.0, 0.0], [0.0, 0.2, 0.6]
    pixels, warnings = _render(_scene(tmp_path, "a.vert", "a.frag", f"uniforms = {{ lights = {rows} }}"))
    assert warnings == []
    assert tuple(pixels[SIZE[1] // 2, SIZE[0] // 2]) == (102, 51, 153)
    with pytest.raises(UniformError, match="lights"):
        _render(_scene(tmp_path, "a.vert", "a.frag", f"uniforms = {{ lights = {rows + [[0.0, 0.0, 0.0]]} }}"))
