//! `vifs animate`: a glTF 2.0 binary (.glb) of a run: the insect built from its parameter set
//! (body an ellipsoid of the body dimensions, each wing its planform), animated from the results
//! (body position and attitude, each wing's stroke and rotation, an arrow per wing scaled and
//! turned with its aerodynamic force at its centre of pressure), and the tunnel walls with their
//! stripes when the system has eyes. glTF is y-up: a root node turns the z-up world into it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::{Value as Json, json};
use vifs_physics::Vector3;
use vifs_physics::aero::{Planform, strips};
use vifs_physics::nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion};
use vifs_physics::wing::{Side, WingFrame};

use vifs_master::system::{Component, System};

/// The insect (and tunnel) as the parameter set describes them.
#[derive(Clone, Debug)]
pub struct Geometry {
    pub body_length: f64,
    pub body_radius: f64,
    pub l1: f64,
    pub wing_length: f64,
    pub mean_chord: f64,
    pub planform: Planform,
    pub rotation_axis: f64,
    pub hinge: Vector3<f64>,
    pub stroke_plane_angle: f64,
    /// Tunnel width and stripe period, when the system has eyes.
    pub tunnel: Option<(f64, f64)>,
    /// Component names of the body, the wings' actuator and the aerodynamics in the results.
    pub names: [String; 3],
}

/// The units drawn without a package, each found in the results by a column it alone writes. Their
/// XML, built in, gives the start values: the units' defaults, the MFI.
const DEFAULT_UNITS: [(&str, &str); 3] = [
    (
        include_str!("../../../modeldescriptions/BodyDynamics.xml"),
        ".quaternion.w",
    ),
    (
        include_str!("../../../modeldescriptions/WingActuator.xml"),
        ".left.rotation_acceleration",
    ),
    (
        include_str!("../../../modeldescriptions/Aerodynamics.xml"),
        ".left.center_of_pressure.x",
    ),
];

/// The MFI with the units' default parameters (no walls), for results without their package.
pub fn default_geometry(csv: &BTreeMap<String, Vec<f64>>) -> Result<Geometry, String> {
    let mut components = Vec::new();
    for (xml, column) in DEFAULT_UNITS {
        let md = vifs_modeldescription::parse(xml)?;
        let name = csv
            .keys()
            .find_map(|k| k.strip_suffix(column).map(str::to_owned))
            .ok_or_else(|| format!("the results have no column ending in {column}"))?;
        components.push(Component::with_start_values(&name, md));
    }
    geometry_of(&components)
}

/// The geometry of a resolved system (its parameter set, inline values, facts and overrides).
pub fn geometry(system: &System) -> Result<Geometry, String> {
    geometry_of(&system.components)
}

fn geometry_of(components: &[Component]) -> Result<Geometry, String> {
    let find = |u: &str| components.iter().find(|c| c.md.model_identifier == u);
    let unit =
        |u: &str| find(u).ok_or_else(|| format!("the system has no {u}: nothing to animate"));
    let (body, aero) = (unit("BodyDynamics")?, unit("Aerodynamics")?);
    let wings_name = find("WingActuator").unwrap_or(aero).name.clone();
    let get = |c: &Component, k: &str| c.number(k);
    let planform = if get(aero, "wing.planform")? == 2.0 {
        Planform::Uniform
    } else {
        Planform::Beta {
            r1: get(aero, "wing.r1")?,
            r2: get(aero, "wing.r2")?,
        }
    };
    let tunnel = match find("OpticFlow") {
        Some(eyes) => Some((get(eyes, "tunnel.width")?, get(eyes, "grating.period")?)),
        None => None,
    };
    Ok(Geometry {
        body_length: get(body, "shape.length")?,
        body_radius: get(body, "shape.radius")?,
        l1: get(body, "shape.l1")?,
        wing_length: get(aero, "wing.length")?,
        mean_chord: get(aero, "wing.mean_chord")?,
        planform,
        rotation_axis: get(aero, "wing.rotation_axis")?,
        hinge: Vector3::new(
            get(aero, "hinge.x")?,
            get(aero, "hinge.y")?,
            get(aero, "hinge.z")?,
        ),
        stroke_plane_angle: get(aero, "stroke_plane_angle")?,
        tunnel,
        names: [body.name.clone(), wings_name, aero.name.clone()],
    })
}

/// Positions, normals (both xyz per vertex) and triangles (vertex indices) of a mesh.
type Triangles = (Vec<f32>, Vec<f32>, Vec<u32>);

/// The indices of the materials in the document's `materials`.
mod material {
    pub const BODY: usize = 0;
    pub const WING: usize = 1;
    pub const FORCE: usize = 2;
    pub const STRIPES: [usize; 2] = [3, 4];
}

/// glTF meshes, accessors and buffer views, their data assembled into one binary buffer.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Json>,
    accessors: Vec<Json>,
    meshes: Vec<Json>,
}

impl Builder {
    fn floats(
        &mut self,
        data: &[f32],
        kind: &str,
        width: usize,
        bounds: bool,
        target: Option<u32>,
    ) -> usize {
        let offset = self.bin.len();
        self.bin.extend(data.iter().flat_map(|x| x.to_le_bytes()));
        let mut view = json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4});
        if let Some(t) = target {
            view["target"] = json!(t);
        }
        self.views.push(view);
        let mut accessor = json!({"bufferView": self.views.len() - 1, "componentType": 5126, "count": data.len() / width, "type": kind});
        if bounds {
            let (mut min, mut max) = (vec![f32::MAX; width], vec![f32::MIN; width]);
            for chunk in data.chunks(width) {
                for (i, &x) in chunk.iter().enumerate() {
                    min[i] = min[i].min(x);
                    max[i] = max[i].max(x);
                }
            }
            accessor["min"] = json!(min);
            accessor["max"] = json!(max);
        }
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    fn indices(&mut self, data: &[u32]) -> usize {
        let offset = self.bin.len();
        self.bin.extend(data.iter().flat_map(|x| x.to_le_bytes()));
        self.views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4, "target": 34963}));
        self.accessors.push(json!({"bufferView": self.views.len() - 1, "componentType": 5125, "count": data.len(), "type": "SCALAR"}));
        self.accessors.len() - 1
    }

    /// A mesh of one primitive; returns its index.
    fn mesh(&mut self, (positions, normals, triangles): &Triangles, material: usize) -> usize {
        let p = self.floats(positions, "VEC3", 3, true, Some(34962));
        let n = self.floats(normals, "VEC3", 3, false, Some(34962));
        let i = self.indices(triangles);
        self.meshes.push(json!({"primitives": [{"attributes": {"POSITION": p, "NORMAL": n}, "indices": i, "material": material}]}));
        self.meshes.len() - 1
    }
}

/// The node tree: each node is added under its parent, and `add` returns the index that
/// animation channels target.
struct Scene {
    nodes: Vec<Json>,
    children: Vec<Vec<usize>>,
}

impl Scene {
    const ROOT: usize = 0;

    fn new(root: Json) -> Self {
        Scene {
            nodes: vec![root],
            children: vec![Vec::new()],
        }
    }

    fn add(&mut self, parent: usize, node: Json) -> usize {
        self.children[parent].push(self.nodes.len());
        self.nodes.push(node);
        self.children.push(Vec::new());
        self.nodes.len() - 1
    }

    fn into_nodes(self) -> Vec<Json> {
        self.nodes
            .into_iter()
            .zip(self.children)
            .map(|(mut node, children)| {
                if !children.is_empty() {
                    node["children"] = json!(children);
                }
                node
            })
            .collect()
    }
}

/// Animation samplers and the channels that drive nodes with them, all keyed on one time input.
struct Channels {
    input: usize,
    samplers: Vec<Json>,
    channels: Vec<Json>,
}

impl Channels {
    fn new(b: &mut Builder, time: &[f64]) -> Self {
        let times: Vec<f32> = time.iter().map(|&t| t as f32).collect();
        Channels {
            input: b.floats(&times, "SCALAR", 1, true, None),
            samplers: Vec::new(),
            channels: Vec::new(),
        }
    }

    /// Keyframes of `node`'s `path`: translations and scales are 3 wide, rotations 4.
    fn add(&mut self, b: &mut Builder, node: usize, path: &str, data: &[f32], width: usize) {
        let kind = if width == 4 { "VEC4" } else { "VEC3" };
        let output = b.floats(data, kind, width, false, None);
        self.samplers
            .push(json!({"input": self.input, "output": output, "interpolation": "LINEAR"}));
        self.channels.push(
            json!({"sampler": self.samplers.len() - 1, "target": {"node": node, "path": path}}),
        );
    }
}

fn ellipsoid(a: f64, b: f64, c: f64, centre_x: f64) -> Triangles {
    let (rings, segments) = (16u32, 24u32);
    let (mut p, mut n, mut t) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..=rings {
        let theta = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..=segments {
            let phi = std::f64::consts::TAU * j as f64 / segments as f64;
            let u = Vector3::new(
                theta.cos(),
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
            );
            p.extend([
                (centre_x + a * u.x) as f32,
                (b * u.y) as f32,
                (c * u.z) as f32,
            ]);
            let normal = Vector3::new(u.x / a, u.y / b, u.z / c).normalize();
            n.extend([normal.x as f32, normal.y as f32, normal.z as f32]);
        }
    }
    for i in 0..rings {
        for j in 0..segments {
            let (k0, k1) = (i * (segments + 1) + j, (i + 1) * (segments + 1) + j);
            t.extend([k0, k1, k0 + 1, k0 + 1, k1, k1 + 1]);
        }
    }
    (p, n, t)
}

/// The wing in its own frame: x along the chord (toward the leading edge), y along the span,
/// the rotation axis at x = 0; both faces, so it shows from either side.
fn wing(g: &Geometry) -> Triangles {
    let s = strips(&g.planform, g.wing_length, g.mean_chord, 24);
    let mut outline: Vec<(f64, f64, f64)> = vec![(0.0, 0.0, 0.0)];
    outline.extend(s.iter().map(|s| {
        (
            s.radius,
            g.rotation_axis * s.chord,
            -(1.0 - g.rotation_axis) * s.chord,
        )
    }));
    outline.push((g.wing_length, 0.0, 0.0));
    let (mut p, mut n, mut t) = (Vec::new(), Vec::new(), Vec::new());
    for side in [1.0f32, -1.0] {
        let base = (p.len() / 3) as u32;
        for &(r, le, te) in &outline {
            p.extend([le as f32, r as f32, 0.0, te as f32, r as f32, 0.0]);
            n.extend([0.0, 0.0, side, 0.0, 0.0, side]);
        }
        for k in 0..outline.len() as u32 - 1 {
            let (a, b) = (base + 2 * k, base + 2 * k + 2);
            if side > 0.0 {
                t.extend([a, a + 1, b, b, a + 1, b + 1]);
            } else {
                t.extend([a, b, a + 1, b, b + 1, a + 1]);
            }
        }
    }
    (p, n, t)
}

/// A unit arrow along +y: a square shaft and a pyramid head.
fn arrow(width: f64) -> Triangles {
    let w = width as f32;
    let (mut p, mut n, mut t) = (Vec::new(), Vec::new(), Vec::new());
    let mut quad = |corners: [[f32; 3]; 4], normal: [f32; 3]| {
        let base = (p.len() / 3) as u32;
        for c in corners {
            p.extend(c);
            n.extend(normal);
        }
        t.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    };
    let h = 0.75f32;
    quad(
        [[-w, 0.0, w], [w, 0.0, w], [w, h, w], [-w, h, w]],
        [0.0, 0.0, 1.0],
    );
    quad(
        [[w, 0.0, -w], [-w, 0.0, -w], [-w, h, -w], [w, h, -w]],
        [0.0, 0.0, -1.0],
    );
    quad(
        [[w, 0.0, w], [w, 0.0, -w], [w, h, -w], [w, h, w]],
        [1.0, 0.0, 0.0],
    );
    quad(
        [[-w, 0.0, -w], [-w, 0.0, w], [-w, h, w], [-w, h, -w]],
        [-1.0, 0.0, 0.0],
    );
    let head = 3.0 * w;
    for (a, b, normal) in [
        ([-head, h, head], [head, h, head], [0.0f32, 0.5, 1.0]),
        ([head, h, -head], [-head, h, -head], [0.0, 0.5, -1.0]),
        ([head, h, head], [head, h, -head], [1.0, 0.5, 0.0]),
        ([-head, h, -head], [-head, h, head], [-1.0, 0.5, 0.0]),
    ] {
        let base = (p.len() / 3) as u32;
        p.extend(a);
        p.extend(b);
        p.extend([0.0, 1.0, 0.0]);
        let length = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
        for _ in 0..3 {
            n.extend(normal.map(|x: f32| x / length));
        }
        t.extend([base, base + 1, base + 2]);
    }
    (p, n, t)
}

/// Stripes of a wall at `y` from x0 to x1 (world, z-up), alternating materials: two meshes.
fn wall(y: f64, x0: f64, x1: f64, period: f64, height: (f64, f64)) -> [Triangles; 2] {
    let mut meshes: [Triangles; 2] = Default::default();
    let normal = if y > 0.0 { -1.0f32 } else { 1.0 };
    let half = 0.5 * period;
    let mut x = (x0 / half).floor() * half;
    while x < x1 {
        let k = ((x / half).round() as i64).rem_euclid(2) as usize;
        let (p, n, t) = &mut meshes[k];
        let base = (p.len() / 3) as u32;
        for (px, pz) in [
            (x, height.0),
            (x + half, height.0),
            (x + half, height.1),
            (x, height.1),
        ] {
            p.extend([px as f32, y as f32, pz as f32]);
            n.extend([0.0, normal, 0.0]);
        }
        t.extend([
            base,
            base + 1,
            base + 2,
            base,
            base + 2,
            base + 3,
            base,
            base + 2,
            base + 1,
            base,
            base + 3,
            base + 2,
        ]);
        x += half;
    }
    meshes
}

fn column<'a>(csv: &'a BTreeMap<String, Vec<f64>>, name: &str) -> Result<&'a [f64], String> {
    csv.get(name)
        .map(Vec::as_slice)
        .ok_or_else(|| format!("the results have no column {name}"))
}

/// The columns `{group}.{axis}` for each axis.
fn columns<'a, const N: usize>(
    csv: &'a BTreeMap<String, Vec<f64>>,
    group: &str,
    axes: [&str; N],
) -> Result<[&'a [f64]; N], String> {
    let mut out = [&[][..]; N];
    for (slot, axis) in out.iter_mut().zip(axes) {
        *slot = column(csv, &format!("{group}.{axis}"))?;
    }
    Ok(out)
}

const XYZ: [&str; 3] = ["x", "y", "z"];

/// The columns that move one wing: its stroke and rotation, and, when the results have them, its
/// aerodynamic force and centre of pressure (body frame).
struct WingColumns<'a> {
    side: Side,
    name: &'static str,
    stroke: &'a [f64],
    rotation: &'a [f64],
    force: Option<[[&'a [f64]; 3]; 2]>,
}

fn wing_columns<'a>(
    csv: &'a BTreeMap<String, Vec<f64>>,
    [_, wings, aero]: &[String; 3],
    side: Side,
) -> Result<WingColumns<'a>, String> {
    let name = match side {
        Side::Left => "left",
        Side::Right => "right",
    };
    let force = |quantity: &str| columns(csv, &format!("{aero}.{name}.{quantity}"), XYZ).ok();
    Ok(WingColumns {
        side,
        name,
        stroke: column(csv, &format!("{wings}.{name}.stroke"))?,
        rotation: column(csv, &format!("{wings}.{name}.rotation"))?,
        force: force("force")
            .zip(force("center_of_pressure"))
            .map(|(f, p)| [f, p]),
    })
}

/// What was written.
#[derive(Debug)]
pub struct Animation {
    pub frames: usize,
    pub duration: f64,
    pub bytes: usize,
}

/// The viewer page `node viewer/build.mjs` writes (three.js bundled in): the one shipped beside
/// this vifs (`target/viewer/` for `target/release/vifs`, the wheel's `vifs/viewer/` for its
/// `vifs/bin/vifs`), else this workspace's.
pub fn default_viewer() -> PathBuf {
    let shipped = crate::commands::shipped("viewer").join("viewer.html");
    if shipped.is_file() {
        return shipped;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/viewer/viewer.html")
}

/// The id of the element that carries an embedded flight (viewer/src/main.js reads it).
pub const EMBEDDED_ID: &str = "vifs-flight";

/// Writes one offline page: the viewer page `viewer` with the animation `glb` inside it (base64
/// in an inert `<script type="application/octet-stream">`, which the viewer plays on load), so
/// nothing is fetched. Returns the page's size in bytes.
pub fn write_html(viewer: &Path, glb: &[u8], out: &Path) -> Result<usize, String> {
    use base64::Engine;
    let page = std::fs::read_to_string(viewer).map_err(|e| {
        format!(
            "no viewer page at {} ({e}): build it with `node viewer/build.mjs`, or give --viewer",
            viewer.display()
        )
    })?;
    let body = page
        .find("<body>")
        .ok_or_else(|| format!("{} is not the viewer page (no <body>)", viewer.display()))?
        + "<body>".len();
    let data = base64::engine::general_purpose::STANDARD.encode(glb);
    let html = format!(
        "{}\n<script type=\"application/octet-stream\" id=\"{EMBEDDED_ID}\">{data}</script>{}",
        &page[..body],
        &page[body..]
    );
    std::fs::write(out, &html).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(html.len())
}

/// 1e4 m/N draws 1 mN as 10 m: beyond that no arrow fits a view of the insect.
pub const MAX_ARROW_SCALE: f64 = 1e4;

/// Writes the .glb of the results `csv` for the insect `g`. Arrows are `arrow_scale` metres long
/// per newton.
pub fn write_glb(
    csv: &BTreeMap<String, Vec<f64>>,
    g: &Geometry,
    arrow_scale: f64,
    out: &Path,
) -> Result<Animation, String> {
    if !(arrow_scale.is_finite() && arrow_scale > 0.0 && arrow_scale <= MAX_ARROW_SCALE) {
        return Err(format!(
            "the arrow scale must be positive, at most {MAX_ARROW_SCALE} m/N, got {} m/N",
            vifs_master::format::number(arrow_scale)
        ));
    }
    let body = &g.names[0];
    let time = column(csv, "time")?;
    if time.is_empty() {
        return Err("the results have no rows: nothing to animate".into());
    }
    let position = columns(csv, &format!("{body}.position"), XYZ)?;
    let attitude = columns(csv, &format!("{body}.quaternion"), ["w", "x", "y", "z"])?;
    let [left, right] = [Side::Left, Side::Right].map(|side| wing_columns(csv, &g.names, side));
    let wings = [left?, right?];

    let mut b = Builder::default();
    let (mut scene, insect, wing_nodes) = insect(&mut b, g, &wings);
    if let Some(tunnel) = g.tunnel {
        walls(&mut b, &mut scene, tunnel, &position);
    }
    let mut channels = Channels::new(&mut b, time);
    animate_insect(&mut b, &mut channels, insect, &position, &attitude);
    for (wing, (node, arrow)) in wings.iter().zip(wing_nodes) {
        animate_wing(&mut b, &mut channels, node, wing, g.stroke_plane_angle);
        if let (Some(arrow), Some(force)) = (arrow, &wing.force) {
            animate_arrow(&mut b, &mut channels, arrow, force, arrow_scale);
        }
    }
    let glb = glb(b, scene, channels, arrow_scale)?;
    std::fs::write(out, &glb).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(Animation {
        frames: time.len(),
        duration: time[time.len() - 1] - time[0],
        bytes: glb.len(),
    })
}

/// The world node (turning the z-up world into glTF's y-up) with the insect under it: its body
/// and, per wing, the wing at its hinge and (when the results have its force) its arrow. Returns
/// the scene, the insect's node and each wing's node with its arrow's.
fn insect(
    b: &mut Builder,
    g: &Geometry,
    wings: &[WingColumns; 2],
) -> (Scene, usize, [(usize, Option<usize>); 2]) {
    let body = b.mesh(
        &ellipsoid(
            0.5 * g.body_length,
            g.body_radius,
            g.body_radius,
            g.l1 - 0.5 * g.body_length,
        ),
        material::BODY,
    );
    let wing_mesh = b.mesh(&wing(g), material::WING);
    let arrow_mesh = b.mesh(&arrow(0.02), material::FORCE);
    let half = std::f64::consts::FRAC_1_SQRT_2;
    let mut scene = Scene::new(json!({"name": "world", "rotation": [-half, 0.0, 0.0, half]}));
    let insect = scene.add(Scene::ROOT, json!({"name": "insect"}));
    scene.add(insect, json!({"name": "body", "mesh": body}));
    let nodes = wings.each_ref().map(|w| {
        let hinge = [g.hinge.x, w.side.sign() * g.hinge.y, g.hinge.z];
        let name = w.name;
        let wing = scene.add(
            insect,
            json!({"name": format!("{name} wing"), "mesh": wing_mesh, "translation": hinge}),
        );
        let arrow = w.force.map(|_| {
            scene.add(
                insect,
                json!({"name": format!("{name} force"), "mesh": arrow_mesh}),
            )
        });
        (wing, arrow)
    });
    (scene, insect, nodes)
}

/// The tunnel's striped walls (`width` apart, stripes of `period`), a little beyond the flight's
/// extent along x and z.
fn walls(b: &mut Builder, scene: &mut Scene, (width, period): (f64, f64), position: &[&[f64]; 3]) {
    let extent = |p: &[f64], margin: f64| {
        (
            p.iter().copied().fold(f64::MAX, f64::min) - margin,
            p.iter().copied().fold(f64::MIN, f64::max) + margin,
        )
    };
    let (x0, x1) = extent(position[0], 0.05);
    let heights = extent(position[2], 0.03);
    for y in [0.5 * width, -0.5 * width] {
        for (k, stripes) in wall(y, x0, x1, period, heights).into_iter().enumerate() {
            if !stripes.2.is_empty() {
                let mesh = b.mesh(&stripes, material::STRIPES[k]);
                scene.add(
                    Scene::ROOT,
                    json!({"name": format!("wall {y:+} stripes {k}"), "mesh": mesh}),
                );
            }
        }
    }
}

/// The insect's position and attitude (world frame).
fn animate_insect(
    b: &mut Builder,
    channels: &mut Channels,
    node: usize,
    position: &[&[f64]; 3],
    attitude: &[&[f64]; 4],
) {
    let n = position[0].len();
    let translations = keys(n, |i| position.map(|p| p[i] as f32));
    let rotations = keys(n, |i| {
        let [w, x, y, z] = attitude.map(|q| q[i]);
        quaternion(&UnitQuaternion::from_quaternion(Quaternion::new(
            w, x, y, z,
        )))
    });
    channels.add(b, node, "translation", &translations, 3);
    channels.add(b, node, "rotation", &rotations, 4);
}

/// A wing turned from the body frame into its own (chord, span, normal) by its stroke and
/// rotation.
fn animate_wing(
    b: &mut Builder,
    channels: &mut Channels,
    node: usize,
    wing: &WingColumns,
    stroke_plane_angle: f64,
) {
    let rotations = keys(wing.stroke.len(), |i| {
        let f = WingFrame::new(
            wing.side,
            wing.stroke[i],
            wing.rotation[i],
            stroke_plane_angle,
        );
        let m = Matrix3::from_columns(&[f.chord, f.span, f.chord.cross(&f.span)]);
        quaternion(&UnitQuaternion::from_rotation_matrix(
            &Rotation3::from_matrix_unchecked(m),
        ))
    });
    channels.add(b, node, "rotation", &rotations, 4);
}

/// A force arrow at the centre of pressure, along the force, `arrow_scale` metres per newton.
fn animate_arrow(
    b: &mut Builder,
    channels: &mut Channels,
    node: usize,
    [force, center_of_pressure]: &[[&[f64]; 3]; 2],
    arrow_scale: f64,
) {
    let n = force[0].len();
    let at = |i: usize| Vector3::new(force[0][i], force[1][i], force[2][i]);
    let translations = keys(n, |i| center_of_pressure.map(|p| p[i] as f32));
    let turns = keys(n, |i| {
        quaternion(
            &UnitQuaternion::rotation_between(&Vector3::y(), &at(i))
                .unwrap_or_else(UnitQuaternion::identity),
        )
    });
    let scales = keys(n, |i| [(at(i).norm() * arrow_scale).max(1e-6) as f32; 3]);
    channels.add(b, node, "translation", &translations, 3);
    channels.add(b, node, "rotation", &turns, 4);
    channels.add(b, node, "scale", &scales, 3);
}

/// One keyframe per row of the results, flattened.
fn keys<const W: usize>(rows: usize, key: impl Fn(usize) -> [f32; W]) -> Vec<f32> {
    (0..rows).flat_map(key).collect()
}

/// glTF's quaternion order: x, y, z, w.
fn quaternion(q: &UnitQuaternion<f64>) -> [f32; 4] {
    [q.i as f32, q.j as f32, q.k as f32, q.w as f32]
}

/// Indexed by the constants of `material`.
fn materials() -> Json {
    json!([
        {"name": "body", "pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.2, 0.15, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.7}},
        {"name": "wing", "pbrMetallicRoughness": {"baseColorFactor": [0.45, 0.6, 0.8, 0.6], "metallicFactor": 0.0, "roughnessFactor": 0.3}, "alphaMode": "BLEND", "doubleSided": true},
        {"name": "force", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.1, 0.1, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5}},
        {"name": "stripe dark", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.1, 0.1, 1.0], "metallicFactor": 0.0}, "doubleSided": true},
        {"name": "stripe light", "pbrMetallicRoughness": {"baseColorFactor": [0.95, 0.95, 0.9, 1.0], "metallicFactor": 0.0}, "doubleSided": true}
    ])
}

/// The binary glTF: a 12-byte header, the JSON chunk padded with spaces and the binary chunk
/// padded with zeros, each to 4 bytes. The arrows' scale [m/N] goes in the asset's extras, for
/// the viewer's legend.
fn glb(
    mut b: Builder,
    scene: Scene,
    channels: Channels,
    arrow_scale: f64,
) -> Result<Vec<u8>, String> {
    pad(&mut b.bin, 0);
    let document = json!({
        "asset": {"version": "2.0", "generator": "vifs animate", "extras": {"arrow_scale": arrow_scale}},
        "scene": 0,
        "scenes": [{"name": "flight", "nodes": [Scene::ROOT]}],
        "nodes": scene.into_nodes(),
        "meshes": b.meshes,
        "materials": materials(),
        "animations": [{"name": "flight", "samplers": channels.samplers, "channels": channels.channels}],
        "buffers": [{"byteLength": b.bin.len()}],
        "bufferViews": b.views,
        "accessors": b.accessors,
    });
    let mut text = serde_json::to_vec(&document).map_err(|e| e.to_string())?;
    pad(&mut text, b' ');
    let total = 12 + 8 + text.len() + 8 + b.bin.len();
    let mut glb = Vec::with_capacity(total);
    glb.extend(b"glTF");
    glb.extend(2u32.to_le_bytes());
    glb.extend((total as u32).to_le_bytes());
    glb.extend((text.len() as u32).to_le_bytes());
    glb.extend(b"JSON");
    glb.extend(&text);
    glb.extend((b.bin.len() as u32).to_le_bytes());
    glb.extend(b"BIN\0");
    glb.extend(&b.bin);
    Ok(glb)
}

/// glTF aligns each chunk to 4 bytes.
fn pad(chunk: &mut Vec<u8>, fill: u8) {
    chunk.resize(chunk.len().next_multiple_of(4), fill);
}
