//! The key tables of every kind of object (the nouns of the language).
//!
//! Defaults are the SML values of the parameter table (src/model/sml_parameters.toml) where one exists;
//! `preset sml` loads the same values with their table references as provenance.

use super::schema::{
    choice, int, num, reference, ClauseSpec, Def, KeySpec, KeyType, Kind, KindSpec,
};
use crate::units::Dim;

const INF: f64 = f64::INFINITY;
const L: &[Dim] = &[Dim::LENGTH];
const T: &[Dim] = &[Dim::TIME];
const V: &[Dim] = &[Dim::VELOCITY];
const M: &[Dim] = &[Dim::MASS];
const J: &[Dim] = &[Dim::INERTIA];
const K: &[Dim] = &[Dim::STIFFNESS];
const C: &[Dim] = &[Dim::DAMPING];
const F: &[Dim] = &[Dim::FREQUENCY];
const ANG: &[Dim] = &[Dim::ANGLE];
const ONE: &[Dim] = &[Dim::NONE];
const ANY: &[Dim] = &[];
const P: &[Dim] = &[Dim::PRESSURE];
const RHO: &[Dim] = &[Dim::DENSITY];
const OHM: &[Dim] = &[Dim::RESISTANCE];
const AMP: &[Dim] = &[Dim::CURRENT];
const KROT: &[Dim] = &[Dim([2, 1, -2, 0, -1])];
const MPL: &[Dim] = &[Dim([-1, 1, 0, 0, 0])];
const EI: &[Dim] = &[Dim([3, 1, -2, 0, 0])];
const K0: &[Dim] = &[Dim([3, 1, -2, -2, 0])];
const AREA: &[Dim] = &[Dim::AREA];
const I4: &[Dim] = &[Dim([4, 0, 0, 0, 0])];
const ACC: &[Dim] = &[Dim::ACCELERATION];
/// Gains: voltage PD (V/m, V*s/m, V/(m*s)) or current PD (A/m, A*s/m).
const GAIN_P: &[Dim] = &[Dim([1, 1, -3, -1, 0]), Dim([-1, 0, 0, 1, 0])];
const GAIN_D: &[Dim] = &[Dim([1, 1, -2, -1, 0]), Dim([-1, 0, 1, 1, 0])];
const GAIN_I: &[Dim] = &[Dim([1, 1, -4, -1, 0]), Dim([-1, 0, -1, 1, 0])];
const WAVE: &[Dim] = &[Dim::WAVENUMBER];

const fn m(name: &'static str, def: f64, help: &'static str) -> KeySpec {
    num(name, M, "kg", Def::Num(def), 0.0, INF, help)
}
const fn j(name: &'static str, def: f64, help: &'static str) -> KeySpec {
    num(name, J, "kg*m^2", Def::Num(def), 0.0, INF, help)
}
const fn k(name: &'static str, def: f64, help: &'static str) -> KeySpec {
    num(name, K, "N/m", Def::Num(def), 0.0, INF, help)
}
const fn c(name: &'static str, def: f64, help: &'static str) -> KeySpec {
    num(name, C, "N*s/m", Def::Num(def), 0.0, INF, help)
}
const fn len(name: &'static str, def: f64, help: &'static str) -> KeySpec {
    num(name, L, "m", Def::Num(def), -INF, INF, help)
}

const VEHICLE_KEYS: &[KeySpec] = &[
    choice(
        "type",
        VEHICLE_TYPES,
        Def::Word("sml"),
        "vehicle family: sml (Transrapid, Shanghai Maglev Line), the small teaching models, or custom (body, spring, magnet and contact clauses)",
    ),
    m("m_c", 39000.0, "car body mass"),
    j("j_c_roll", 64600.0, "car body roll inertia"),
    j("j_c_pitch", 1.75e6, "car body pitch inertia"),
    j("j_c_yaw", 1.76e6, "car body yaw inertia"),
    m("m_b", 1320.0, "bogie mass (per bogie of two C-frames)"),
    j("j_b_roll", 580.0, "bogie roll inertia"),
    j("j_b_pitch", 220.0, "bogie pitch inertia"),
    j("j_b_yaw", 1100.0, "bogie yaw inertia"),
    m("m_t", 80.0, "rocker mass"),
    j("j_t_roll", 10.0, "rocker roll inertia"),
    m("m_s", 603.0, "levitation magnet mass (12 poles)"),
    j("j_s_pitch", 434.0, "levitation magnet pitch inertia"),
    m("m_g", 387.0, "guidance magnet mass"),
    j("j_g_yaw", 187.0, "guidance magnet yaw inertia"),
    k("k_ctz", 2e6, "car body-rocker vertical spring"),
    c("c_ctz", 5000.0, "car body-rocker vertical damper"),
    k("k_cty", 2e6, "car body-rocker lateral spring"),
    c("c_cty", 2000.0, "car body-rocker lateral damper"),
    k("k_ttz", 2e5, "rocker-rocker vertical spring"),
    k("k_az", 1.9e6, "air spring (rocker-bogie)"),
    num(
        "k_bb",
        KROT,
        "N*m/rad",
        Def::Num(1e6),
        0.0,
        INF,
        "bogie anti-roll spring between the two C-frames",
    ),
    k(
        "k_bsz",
        2e7,
        "bogie-levitation magnet vertical spring (per connection)",
    ),
    c(
        "c_bsz",
        5000.0,
        "bogie-levitation magnet vertical damper (per connection)",
    ),
    k(
        "k_bgy",
        2.8e7,
        "bogie-guidance magnet lateral spring (per connection)",
    ),
    c(
        "c_bgy",
        500.0,
        "bogie-guidance magnet lateral damper (per connection)",
    ),
    len(
        "h_c",
        1.52,
        "car body: lateral half-distance of the rocker connections",
    ),
    len(
        "v_c",
        0.911,
        "car body: lateral springs below the centre of mass",
    ),
    len("h_b", 1.4, "bogie: lateral arm"),
    len("pole_pitch", 0.258, "levitation pole pitch"),
    int(
        "guidance_poles",
        12,
        1,
        24,
        "guidance poles per magnet, spread over its length with the same total force, bias and stiffness: 12 (default) puts one at every levitation pole, as a magnet's force is spread; 3 reproduces the source's 3 equivalent poles at 1.032 m, which pulse every bracket at v/1.032 m (116 Hz and 463 -/+ 116 Hz sidebands at 430 km/h, absent from the measured girder)",
    ),
    num(
        "pole_face",
        L,
        "m",
        Def::Num(0.0),
        0.0,
        0.258,
        "width of a levitation pole's face along the track: 0 (default) puts each pole's force at one point; a width w spreads it over 3 points at -w/3, 0, +w/3 (the midpoint rule of the face), one coil whose force at each point follows the gap there, which smooths the second pole-passing harmonic (926 Hz at 430 km/h) that point forces overstate",
    ),
    num(
        "end_pole",
        ONE,
        "",
        Def::Num(1.0),
        0.1,
        1.0,
        "size of a levitation magnet's first and last pole relative to its inner ones (force, coil and controller scaled together): 1 (default) is a uniform magnet; 0.5 gives the end poles half the face, as a magnet whose end poles return their flux through one neighbour only would have; the magnet ends then mark every 3.096 m of the comb",
    ),
    num(
        "length",
        L,
        "m",
        Def::Num(24.768),
        1.0,
        200.0,
        "vehicle length (8 magnet lengths); the spacing of the cars of a train",
    ),
    // Keys of the small models (type=single-pole|quarter-car|four-magnet|sprung-mass);
    // their defaults depend on the type and are listed in the help of each key.
    num("mass", M, "kg", Def::None, 0.0, INF, "single-pole: magnet mass (default: one pole's nominal force / g)"),
    num("m_body", M, "kg", Def::None, 0.0, INF, "car body mass (defaults: quarter-car 2800 kg, four-magnet 20000 kg, sprung-mass 10000 kg)"),
    num("j_body_pitch", J, "kg*m^2", Def::None, 0.0, INF, "four-magnet: car body pitch inertia (defaults: four-magnet 5e5 kg*m^2)"),
    num("m_magnet", M, "kg", Def::None, 0.0, INF, "magnet mass (defaults: quarter-car 603 kg, four-magnet 603 kg)"),
    num("j_magnet_pitch", J, "kg*m^2", Def::None, 0.0, INF, "four-magnet: magnet pitch inertia (defaults: four-magnet 434 kg*m^2)"),
    num("m_wheel", M, "kg", Def::None, 0.0, INF, "sprung-mass: unsprung (wheel) mass (defaults: sprung-mass 1000 kg)"),
    num("k", K, "N/m", Def::None, 0.0, INF, "suspension stiffness (defaults: quarter-car 2e5 N/m, four-magnet 2e7 N/m per connection, sprung-mass 1e6 N/m)"),
    num("c", C, "N*s/m", Def::None, 0.0, INF, "suspension damping (defaults: quarter-car 5000 N*s/m, four-magnet 5000 N*s/m per connection, sprung-mass 1e4 N*s/m)"),
    num("k_contact", K, "N/m", Def::None, 0.0, INF, "sprung-mass: linear wheel-rail contact stiffness (defaults: sprung-mass 1e9 N/m)"),
    choice("side", &["left", "right", "centre"], Def::None, "single-pole, sprung-mass: the rail it runs on (default left); centre: on the track centreline, its pole or contact split in two equal halves on both rails, so the girder takes the load on its axis without torsion"),
    KeySpec { name: "poles", ty: KeyType::Int { min: 1, max: 1000 }, default: Def::None, unit: "", help: "quarter-car: poles of the magnet (defaults: quarter-car 12)" },
    num("magnet_pitch", L, "m", Def::None, 0.0, INF, "four-magnet: magnet centre spacing (defaults: four-magnet 3.096 m)"),
    num("corbel", L, "m", Def::None, 0.0, INF, "four-magnet: connection offset from the magnet centre (defaults: four-magnet 1.3 m)"),
];

/// The vehicle families `type=` accepts.
pub const VEHICLE_TYPES: &[&str] = &[
    "sml",
    "single-pole",
    "quarter-car",
    "four-magnet",
    "sprung-mass",
    "custom",
];

const P3: Option<usize> = Some(3);
const BODY_KEYS: &[KeySpec] = &[
    KeySpec { name: "name", ty: KeyType::Text, default: Def::None, unit: "", help: "body name (unique in the vehicle; 'ground' is the fixed support)" },
    num("mass", M, "kg", Def::None, 0.0, INF, "mass"),
    KeySpec { name: "inertia", ty: KeyType::NumberList { dims: J, len: P3 }, default: Def::None, unit: "kg*m^2", help: "principal inertias [roll, pitch, yaw] (default 0)" },
    KeySpec { name: "at", ty: KeyType::NumberList { dims: L, len: P3 }, default: Def::None, unit: "m", help: "centre of mass [x, y, z] in the vehicle frame (default [0, 0, 0])" },
    KeySpec { name: "dofs", ty: KeyType::Text, default: Def::Word("z"), unit: "", help: "its degrees of freedom among y z roll pitch yaw: a word or a quoted list, dofs=z or dofs=\"z pitch\"" },
    choice("group", &["car", "bogie", "frame", "rocker", "lev_magnet", "guid_magnet", "wheel", "other"], Def::None, "what it is, for channels and mode names (default: car for the first body; a body carrying magnets is a magnet, one with a contact a wheel)"),
    KeySpec { name: "follows", ty: KeyType::Text, default: Def::None, unit: "", help: "master body (defined earlier): the DOFs not listed follow it rigidly (a hinge)" },
];
const KROT_C: &[Dim] = &[Dim([2, 1, -1, 0, -1])];
const SPRING_DIMS_K: &[Dim] = &[Dim::STIFFNESS, Dim([2, 1, -2, 0, -1])];
const SPRING_DIMS_C: &[Dim] = &[Dim::DAMPING, KROT_C[0]];
const SPRING_KEYS: &[KeySpec] = &[
    KeySpec {
        name: "a",
        ty: KeyType::Text,
        default: Def::None,
        unit: "",
        help: "first body (or ground)",
    },
    KeySpec {
        name: "b",
        ty: KeyType::Text,
        default: Def::None,
        unit: "",
        help: "second body (or ground); elongation = motion of b - motion of a",
    },
    num(
        "k",
        SPRING_DIMS_K,
        "N/m",
        Def::None,
        0.0,
        INF,
        "stiffness (N*m/rad for dir=roll|pitch|yaw)",
    ),
    num(
        "c",
        SPRING_DIMS_C,
        "N*s/m",
        Def::Num(0.0),
        0.0,
        INF,
        "damping (N*m*s/rad for rotations)",
    ),
    choice(
        "dir",
        &["x", "y", "z", "roll", "pitch", "yaw"],
        Def::Word("z"),
        "direction of a translational spring, or the axis of a rotational one",
    ),
    KeySpec {
        name: "at",
        ty: KeyType::NumberList { dims: L, len: P3 },
        default: Def::None,
        unit: "m",
        help: "attachment point [x, y, z] on both bodies (default: midway between them)",
    },
];
const MAGNET_KEYS: &[KeySpec] = &[
    KeySpec {
        name: "body",
        ty: KeyType::Text,
        default: Def::None,
        unit: "",
        help: "body carrying the magnet",
    },
    choice(
        "kind",
        &["lev", "guid"],
        Def::Word("lev"),
        "levitation (force up) or guidance (lateral)",
    ),
    KeySpec {
        name: "poles",
        ty: KeyType::Int { min: 1, max: 1000 },
        default: Def::Int(12),
        unit: "",
        help: "number of poles",
    },
    num(
        "pitch",
        L,
        "m",
        Def::Num(0.258),
        0.0,
        INF,
        "pole pitch (poles centred on the magnet centre)",
    ),
    KeySpec {
        name: "at",
        ty: KeyType::NumberList { dims: L, len: P3 },
        default: Def::None,
        unit: "m",
        help: "magnet centre [x, y, z] (default: the body's position)",
    },
    choice(
        "side",
        &["left", "right"],
        Def::Word("left"),
        "side of the track",
    ),
    num(
        "size",
        ONE,
        "",
        Def::Num(1.0),
        0.0,
        INF,
        "pole size relative to a standard pole (scales K0, R0 and gains)",
    ),
];
const CONTACT_KEYS: &[KeySpec] = &[
    KeySpec {
        name: "body",
        ty: KeyType::Text,
        default: Def::None,
        unit: "",
        help: "body in contact with the rail",
    },
    num(
        "k",
        K,
        "N/m",
        Def::None,
        0.0,
        INF,
        "contact stiffness (linearised Hertz)",
    ),
    num("c", C, "N*s/m", Def::Num(0.0), 0.0, INF, "contact damping"),
    choice(
        "dir",
        &["vertical", "lateral"],
        Def::Word("vertical"),
        "direction of the contact force",
    ),
    KeySpec {
        name: "at",
        ty: KeyType::NumberList { dims: L, len: P3 },
        default: Def::None,
        unit: "m",
        help: "contact point [x, y, z] (default: the body's position)",
    },
    choice("side", &["left", "right"], Def::Word("left"), "rail"),
];

const VEHICLE_CLAUSES: &[ClauseSpec] = &[
    ClauseSpec {
        name: "body",
        positional: &["name"],
        keys: BODY_KEYS,
        noise: &[],
        required: &["name", "mass"],
        help: "a rigid body: body NAME mass=M [inertia=[Jx, Jy, Jz]] [at=[x, y, z]] dofs=z|\"z pitch\" [group=…] [follows=BODY]",
    },
    ClauseSpec {
        name: "spring",
        positional: &["a", "b"],
        keys: SPRING_KEYS,
        noise: &["to"],
        required: &["a", "b", "k"],
        help: "a spring-damper: spring A B k=K [c=C] [dir=z] [at=[x, y, z]] (A or B may be ground)",
    },
    ClauseSpec {
        name: "magnet",
        positional: &["body", "kind"],
        keys: MAGNET_KEYS,
        noise: &[],
        required: &["body"],
        help: "an electromagnet: magnet BODY lev|guid [poles=12] [pitch=0.258 m] [at=[x, y, z]] [side=left]",
    },
    ClauseSpec {
        name: "contact",
        positional: &["body"],
        keys: CONTACT_KEYS,
        noise: &[],
        required: &["body", "k"],
        help: "a wheel-rail contact point: contact BODY k=K [c=C] [dir=vertical] [at=[x, y, z]]",
    },
];

const CONTROLLER_KEYS: &[KeySpec] = &[
    choice(
        "type",
        &["pd", "pd-current", "pid", "lqr"],
        Def::Word("pd"),
        "gap control law: voltage PD of the source, PD on current, voltage PID, LQR",
    ),
    num(
        "kp",
        GAIN_P,
        "V/m",
        Def::Num(4000.0),
        -INF,
        INF,
        "proportional gain (V/m; A/m for pd-current)",
    ),
    num(
        "kd",
        GAIN_D,
        "V*s/m",
        Def::Num(2000.0),
        -INF,
        INF,
        "derivative gain (V*s/m; A*s/m for pd-current)",
    ),
    num(
        "ki",
        GAIN_I,
        "V/m/s",
        Def::Num(0.0),
        -INF,
        INF,
        "integral gain (pid)",
    ),
    num(
        "tau_i",
        T,
        "s",
        Def::None,
        0.0,
        INF,
        "leak time constant of the pid integral, dz/dt = e - z/tau_i (unset: a pure integrator; a guidance magnet integrates its opposed pair's lateral position error, never the gauge; a leak bounds the windup while a coil sits at zero current)",
    ),
    num(
        "r0",
        OHM,
        "ohm",
        Def::Num(1.0),
        0.0,
        INF,
        "coil resistance per pole circuit",
    ),
    num("h0", L, "mm", Def::Num(0.010), 1e-4, 0.1, "nominal air gap"),
    num(
        "i0",
        AMP,
        "A",
        Def::Num(17.51),
        0.0,
        INF,
        "nominal coil current",
    ),
    num(
        "k0",
        K0,
        "N*m^2/A^2",
        Def::Num(9.161e-4),
        0.0,
        INF,
        "force coefficient mu0 Nm^2 Aw / 4",
    ),
    num(
        "q_gap",
        ANY,
        "",
        Def::Num(1e8),
        0.0,
        INF,
        "LQR weight on the gap error",
    ),
    num(
        "q_rate",
        ANY,
        "",
        Def::Num(1e3),
        0.0,
        INF,
        "LQR weight on the gap rate",
    ),
    num(
        "r_weight",
        ANY,
        "",
        Def::Num(1.0),
        0.0,
        INF,
        "LQR weight on the control voltage",
    ),
    num(
        "i_max",
        AMP,
        "A",
        Def::None,
        0.0,
        INF,
        "largest coil current of a standard pole (default 2 i0): guidance force capacity K0 (i_max/h0)^2 per pole, checked on curves",
    ),
    choice(
        "mode",
        &["per-pole", "per-magnet", "rigid-magnet", "half-magnet", "series-magnet", "rigid-half-magnet"],
        Def::Word("per-pole"),
        "per-pole: one controller per pole on its own gap; per-magnet: one per magnet on the mean gap of its poles (the magnet's own pitch or yaw is then uncontrolled); rigid-magnet: one per magnet on the rigid fit of its gaps (mean + slope along the magnet: heave and pitch, or lateral and yaw, both controlled; pole-to-pole ripple shared by its poles; integral action on the mean); half-magnet: each half of a magnet one circuit, its coils in series on one chopper (one current) and one controller on the half's mean gap (each pole's force follows its own gap at the common current; the two halves hold heave and pitch); series-magnet: the whole magnet one such circuit on its mean gap (its pitch left to its corbel springs); rigid-half-magnet: the half-magnet circuits driven by one controller per magnet on the rigid fit of all its gaps, each half at its own place on the fit",
    ),
    choice(
        "force",
        &["poles", "concentrated"],
        Def::Word("poles"),
        "every pole, or one concentrated force per magnet",
    ),
];

const TRAIN_KEYS: &[KeySpec] = &[
    reference("vehicle", Kind::Vehicle, "vehicle of every car"),
    int("cars", 5, 1, 50, "number of vehicles"),
    num(
        "speed",
        V,
        "km/h",
        Def::Num(430.0 / 3.6),
        0.0,
        250.0,
        "running speed",
    ),
    reference(
        "controller",
        Kind::Controller,
        "gap controller of the levitation magnets (and of the guidance magnets when guidance= is not given); its coil data (r0, h0, i0, k0) and mode serve both",
    ),
    reference(
        "guidance",
        Kind::Controller,
        "gap controller of the guidance magnets (default: the controller= one); only its law, gains and i_max are read",
    ),
    num(
        "accel",
        ACC,
        "m/s^2",
        Def::Num(0.0),
        -1.5,
        1.5,
        "along-track acceleration (braking < 0)",
    ),
    num(
        "start",
        L,
        "m",
        Def::None,
        -INF,
        INF,
        "arc position of the train's head at t = 0 (default: just before the first span)",
    ),
];

const VIADUCT_KEYS: &[KeySpec] = &[
    int("spans", 5, 1, 200, "number of spans"),
    num("start", L, "m", Def::Num(0.0), 0.0, INF, "arc position of the first span's start on the route"),
    num("span", L, "m", Def::Num(24.768), 1.0, 200.0, "span length (SML: 8 functional units of 3.096 m)"),
    choice("girder", &["sml", "sml-light", "shell", "user"], Def::Word("sml"), "girder section: calibrated SML equivalent beam (12.6 t/m), the lighter 7 t/m reading, shell (the SML box girder as flat shells: 1.6 m deep, 2.8 m top slab, slabs 0.40/0.30 m, webs 0.40 m, 7.1 t/m, f1 about 6 Hz; deck[n].* channels; steps with method=substructure by default; its deck accelerations need solver dt=1e-4 s, see help solver), or user"),
    choice("mesh", &["fine", "coarse"], Def::Word("fine"), "shell girder mesh: fine (0.35 m across, 2 elements per bracket pitch) or coarse (0.7 m, 1 per pitch: faster, softer local deck)"),
    num("mass", MPL, "t/m", Def::None, 0.0, INF, "user girder mass per length"),
    num("ei", EI, "N*m^2", Def::None, 0.0, INF, "user girder vertical bending stiffness"),
    num("e", P, "GPa", Def::Num(39e9), 0.0, INF, "concrete Young's modulus"),
    num("g", P, "GPa", Def::Num(16.25e9), 0.0, INF, "concrete shear modulus"),
    num("density", RHO, "kg/m^3", Def::Num(2551.0), 0.0, INF, "concrete density"),
    num("area", AREA, "m^2", Def::None, 0.0, INF, "user section area"),
    num("iy", I4, "m^4", Def::None, 0.0, INF, "user section second moment about the lateral axis (vertical bending)"),
    num("iz", I4, "m^4", Def::None, 0.0, INF, "user section second moment about the vertical axis (lateral bending)"),
    num("j", I4, "m^4", Def::None, 0.0, INF, "user section torsion constant"),
    choice("theory", &["euler-bernoulli", "timoshenko"], Def::None, "user girder beam theory (default: euler-bernoulli for mass= and ei=, no shear deformation or rotary inertia; timoshenko when area= or shear= is given)"),
    num("shear", ONE, "", Def::None, 0.0, 1.0, "user girder shear area factor k (shear area k·A; default 0.5 under theory=timoshenko)"),
    choice("rails", &["units", "none"], Def::Word("units"), "rails as 3.096 m functional units on brackets, or none"),
    choice("bearings", &["elastic", "rigid"], Def::Word("elastic"), "elastic bearings (4 spring-dampers each) or rigid supports"),
    num("piers", L, "m", Def::Num(10.0), 0.0, 100.0, "pier height (0 m: no piers)"),
    choice("model", &["full", "simply-supported"], Def::Word("full"), "full viaduct, or the girder alone as a simply supported beam"),
    choice("continuity", &["simple", "continuous"], Def::Word("simple"), "separate simply supported girders per span (SML), or one girder continuous over the interior supports"),
    num("zeta", ONE, "%", Def::Num(0.02), 0.0, 1.0, "damping ratio of damping=rayleigh (at f1 and f2) or damping=constant"),
    num("f1", F, "Hz", Def::Num(6.0), 0.0, INF, "first Rayleigh frequency"),
    num("f2", F, "Hz", Def::Num(500.0), 0.0, INF, "second Rayleigh frequency"),
    choice("damping", &["sml", "rayleigh", "constant", "table", "source"], Def::Word("sml"), "structural damping as modal ratios zeta(f): sml (calibrated: 2 % from 6 to 100 Hz, then linear in log f to 3 % at 463 Hz and 13 % at 926 Hz, constant beyond), rayleigh (zeta at f1 and f2), constant (zeta), table (table_f, table_zeta: linear in log f, constant beyond the ends), or source (the printed alpha = 0.2368, beta = 8.8e-5). Modal and substructured steppers give every mode zeta(f) exactly; direct ones use alpha M + beta K fitted at 6, 38.6, 463, 926 Hz (show prints both). Giving zeta, f1 or f2 without damping= means rayleigh"),
    KeySpec { name: "table_f", ty: KeyType::NumberList { dims: F, len: None }, default: Def::None, unit: "Hz", help: "damping=table: the frequencies, increasing (up to 8), e.g. [6 Hz, 100 Hz, 463 Hz, 926 Hz]" },
    KeySpec { name: "table_zeta", ty: KeyType::NumberList { dims: ONE, len: None }, default: Def::None, unit: "%", help: "damping=table: the damping ratio at each table_f, e.g. [2 %, 2 %, 6 %, 8 %]" },
    int("elements", 4, 1, 64, "girder elements per functional unit (mesh density)"),
    num("cutoff", F, "Hz", Def::None, 1.0, INF, "modal cut-off frequency: global modes for method=modal (default 1000 Hz; a run is refused when more than 1500 modes lie below it, counted before the solve), fixed-interface span modes for method=substructure (default 1500 Hz)"),
    choice("method", &["direct", "modal", "substructure"], Def::Word("direct"), "time integration: direct implicit Newmark (sparse Cholesky, factored once; the default, except for girder=shell left at the default), modal superposition with static correction, or substructure (span-wise Craig-Bampton: each span's modes with its interface held up to the cut-off plus the static correction of the rest at the rail DOFs, spans coupled through bearings and piers; identical spans share one reduction, cached for the session; the default for girder=shell, about 20x faster than direct there)"),
    choice("windows", &["on", "off"], Def::Word("on"), "method=direct on a long viaduct: solve on windows along it, the first solve of a step as two overlapping halves and the coupling corrections around the train, both on two threads (the effective stiffness's inverse is local: equal to the global solve to rounding, with a margin measured when the run starts); off: one global solve per trial, to compare"),
];

const ROUTE_KEYS: &[KeySpec] = &[
    num(
        "gauge",
        L,
        "m",
        Def::Num(2.24),
        0.5,
        5.0,
        "rail spacing used for cant (SML hg)",
    ),
    choice(
        "origin",
        &["centreline", "inner-rail"],
        Def::Word("centreline"),
        "origin of the trajectory frames",
    ),
    choice(
        "cant_along",
        &["height", "angle"],
        Def::Word("height"),
        "what follows the transition form along a transition: the rails' height difference (the source's reading; the cant angle is asin(HD/hg)) or the cant angle itself (HD = hg sin(angle)); the two agree at the ends, at the SML transition's midpoint 5.967 deg against 6.000 deg",
    ),
];

const FORMS: &[&str] = &["clothoid", "fifth", "seventh", "cosine", "sinusoid"];

const SECTION_STRAIGHT: &[KeySpec] =
    &[num("length", L, "m", Def::None, 0.0, INF, "section length")];
const SECTION_CIRCULAR: &[KeySpec] = &[
    num("length", L, "m", Def::None, 0.0, INF, "arc length"),
    num(
        "radius",
        L,
        "m",
        Def::None,
        -INF,
        INF,
        "radius (negative: curving right)",
    ),
    num("cant", ANG, "deg", Def::Num(0.0), -1.5, 1.5, "cant angle"),
    num(
        "hd",
        L,
        "mm",
        Def::None,
        -INF,
        INF,
        "cant as height difference of the rails (instead of cant)",
    ),
];
const SECTION_TRANSITION: &[KeySpec] = &[
    choice(
        "form",
        FORMS,
        Def::Word("sinusoid"),
        "transition form f(xi)",
    ),
    num("length", L, "m", Def::None, 0.0, INF, "transition length"),
    num(
        "radius",
        L,
        "m",
        Def::None,
        -INF,
        INF,
        "radius at the end (omit or 0 for straight)",
    ),
    num(
        "cant",
        ANG,
        "deg",
        Def::Num(0.0),
        -1.5,
        1.5,
        "cant at the end",
    ),
    num(
        "hd",
        L,
        "mm",
        Def::None,
        -INF,
        INF,
        "cant at the end as height difference",
    ),
];
const SECTION_CURVE: &[KeySpec] = &[
    num(
        "deflection",
        ANG,
        "rad",
        Def::None,
        -3.2,
        3.2,
        "deflection angle between the two straights",
    ),
    num(
        "radius",
        L,
        "m",
        Def::None,
        0.0,
        INF,
        "radius of the circular arc",
    ),
    num(
        "transition",
        L,
        "m",
        Def::None,
        0.0,
        INF,
        "length of each transition",
    ),
    num(
        "cant",
        ANG,
        "deg",
        Def::Num(0.0),
        -1.5,
        1.5,
        "cant on the arc",
    ),
    choice("form", FORMS, Def::Word("sinusoid"), "transition form"),
];

const ROUTE_CLAUSES: &[ClauseSpec] = &[
    ClauseSpec {
        name: "straight",
        positional: &["length"],
        keys: SECTION_STRAIGHT,
        noise: &[],
        required: &["length"],
        help: "straight track: straight LENGTH",
    },
    ClauseSpec {
        name: "circular",
        positional: &["length"],
        keys: SECTION_CIRCULAR,
        noise: &[],
        required: &["length", "radius"],
        help: "circular arc: circular LENGTH radius=R cant=D",
    },
    ClauseSpec {
        name: "transition",
        positional: &["form", "length"],
        keys: SECTION_TRANSITION,
        noise: &["to"],
        required: &["length"],
        help: "transition from the previous state: transition FORM LENGTH to radius=R cant=D",
    },
    ClauseSpec {
        name: "curve",
        positional: &[],
        keys: SECTION_CURVE,
        noise: &[],
        required: &["deflection", "radius", "transition"],
        help: "a whole curve between two straights: transition in, arc, transition out",
    },
];

const IRREGULARITY_KEYS: &[KeySpec] = &[
    choice("psd", &["sml", "low-speed", "power-law", "two-pole", "custom", "none"], Def::Word("sml"), "spectrum: SML high-speed set (Shi 2014, vertical signs corrected), medium/low-speed set (Zhang 2011), simple forms, or custom"),
    int("seed", 1, 0, i64::MAX, "random phase seed"),
    int("terms", 2000, 1, 1_000_000, "number of cosine terms"),
    num("stator", L, "mm", Def::Num(0.001), 0.0, 0.01, "maximum stator installation offset (uniform 0..stator per pole pitch)"),
    num("lmin", L, "m", Def::Num(0.258), 0.0, INF, "shortest wavelength"),
    num("lmax", L, "m", Def::Num(150.0), 0.0, INF, "longest wavelength"),
    num("scale", ONE, "", Def::Num(1.0), 0.0, INF, "amplitude scale factor"),
    choice("coherence", &["independent", "common", "long-waves"], Def::Word("independent"), "left/right relation of the two rails' profiles (each keeps its PSD): independent (the cross-level and gauge get the full 2S), common (one profile for both rails), or long-waves (correlation rho = exp(-(coherence_length/wavelength)^2): long waves, from the one girder under both rails, common; short waves, each rail's own brackets and stator packs, independent)"),
    num("coherence_length", L, "m", Def::Num(6.192), 0.0, INF, "coherence=long-waves: wavelength lc of the transition (rho = 0.37 at lc; default two functional units of 3.096 m)"),
    choice("coherence_planes", &["both", "vertical", "lateral"], Def::Word("both"), "planes the coherence applies to (the other stays independent)"),
    KeySpec { name: "vertical", ty: KeyType::NumberList { dims: ONE, len: Some(7) }, default: Def::None, unit: "", help: "custom seven-parameter set [A,B,C,D,E,F,G] for vertical profiles" },
    KeySpec { name: "lateral", ty: KeyType::NumberList { dims: ONE, len: Some(7) }, default: Def::None, unit: "", help: "custom seven-parameter set for lateral profiles" },
    num("a", ANY, "", Def::None, 0.0, INF, "power law S = a / Omega^n, or two-pole A_v"),
    num("n", ONE, "", Def::Num(2.0), 0.0, 10.0, "power-law exponent"),
    num("wc", WAVE, "rad/m", Def::Num(0.8246), 0.0, INF, "two-pole Omega_c"),
    num("wr", WAVE, "rad/m", Def::Num(0.0206), 0.0, INF, "two-pole Omega_r"),
];

const SOLVER_KEYS: &[KeySpec] = &[
    reference(
        "train",
        Kind::Train,
        "train to run (default: the last defined)",
    ),
    reference(
        "route",
        Kind::Route,
        "route to run on (default: the last defined)",
    ),
    reference(
        "viaduct",
        Kind::Viaduct,
        "viaduct on the route (default: the last defined)",
    ),
    reference(
        "irregularity",
        Kind::Irregularity,
        "guideway irregularities (default: the last defined)",
    ),
    num("dt", T, "s", Def::Num(1e-4), 1e-8, 1.0, "time step (resolve the pole-passing frequency v/0.258 m with about 10 steps per period: 2e-4 s at 430 km/h, 3e-4 s at 300 km/h; that gives displacements, but the deck and girder accelerations of a shell girder above a few hundred Hz need 1e-4 s (the SML shell study's sensor peak is then within 1 % of its converged value; a single car's peak needs 2.5e-5 s), and a run with girder=shell above 1e-4 s prints a note saying so)"),
    choice(
        "method",
        &["newmark", "hht", "generalised-alpha", "central"],
        Def::Word("newmark"),
        "time integration of train and viaduct (every viaduct method): newmark = average acceleration (beta = 1/4, gamma = 1/2, no numerical damping), hht = HHT-alpha (Hilber-Hughes-Taylor 1977, key alpha), generalised-alpha (Chung-Hulbert 1993, key rho_inf): both second-order and unconditionally stable, damping high frequencies; central = explicit central difference (the source's scheme, dt ≈ 4e-6 s)",
    ),
    num(
        "alpha",
        ONE,
        "",
        Def::Num(-0.05),
        -1.0 / 3.0,
        0.0,
        "HHT alpha for method=hht, in [-1/3, 0] (0: average acceleration); default -0.05: a light dissipation chosen here (spectral radius (1+alpha)/(1-alpha) = 0.905 at high frequency), HHT 1977 range down to -1/3",
    ),
    num(
        "rho_inf",
        ONE,
        "",
        Def::Num(0.9),
        0.0,
        1.0,
        "spectral radius at infinite frequency for method=generalised-alpha, in [0, 1] (1: no numerical damping, 0: asymptotic annihilation); default 0.9, about the high-frequency damping of HHT alpha = -0.05",
    ),
    num(
        "tol",
        ONE,
        "",
        Def::Num(1e-4),
        0.0,
        1.0,
        "coupling tolerance, relative to the controller's nominal gap h0: iterate until gaps and rail motion under the poles change by less than tol × h0 (1e-4 × 10 mm = 1 µm: the SML studies converge at the second viaduct solve of every step, and peaks change < 0.05 % against 1e-8, far less than halving dt changes the accelerations)",
    ),
    int(
        "max_iter",
        20,
        1,
        1000,
        "maximum coupling iterations per step",
    ),
    num(
        "duration",
        T,
        "s",
        Def::None,
        0.0,
        INF,
        "simulated time (default: until the train has left the spans)",
    ),
    choice(
        "coupling",
        &["flexible", "rigid", "moving-force"],
        Def::Word("flexible"),
        "train-viaduct coupling",
    ),
    int("record", 1, 1, 1_000_000, "record every N-th step"),
    choice(
        "ahead",
        &["on", "off"],
        Def::Word("on"),
        "on: while a step runs, a second thread computes the next step's inputs that depend on time alone (the irregularity under every pole and, on the direct viaduct, the poles' weights on the rails: the poles ride at prescribed positions, so both are known a step ahead); off: each step computes them itself, on one thread. The results are the same bit for bit",
    ),
    num("g", ACC, "m/s^2", Def::Num(9.81), 1.0, 100.0, "gravitational acceleration of the vehicles' weight and their controllers' nominal mass (benchmarks quote 9.8 or 9.80665)"),
];

const SIGNAL_KEYS: &[KeySpec] = &[
    choice(
        "shape",
        &["sine", "chirp", "step", "noise"],
        Def::Word("sine"),
        "waveform",
    ),
    num(
        "freq",
        F,
        "Hz",
        Def::Num(1.0),
        0.0,
        INF,
        "frequency (start frequency of a chirp)",
    ),
    num(
        "freq_end",
        F,
        "Hz",
        Def::None,
        0.0,
        INF,
        "end frequency of a chirp",
    ),
    num(
        "amplitude",
        ANY,
        "",
        Def::Num(1.0),
        -INF,
        INF,
        "amplitude (its unit becomes the channel's unit)",
    ),
    num(
        "duration",
        T,
        "s",
        Def::Num(1.0),
        0.0,
        1e6,
        "length of the signal",
    ),
    num("dt", T, "s", Def::Num(1e-3), 1e-9, INF, "sampling interval"),
    num("phase", ANG, "deg", Def::Num(0.0), -INF, INF, "phase"),
    int("seed", 1, 0, i64::MAX, "noise seed"),
];

pub static KINDS: &[KindSpec] = &[
    KindSpec {
        kind: Kind::Vehicle,
        help: "a vehicle (car): bodies, suspension and magnets; type=sml, a small model (single-pole, quarter-car, four-magnet, sprung-mass) with its keys, or type=custom described body by body in comma-separated clauses. Channels of a non-SML train: car[k] is car k's body of group car (else its first body), magnet[m].lev.left (guid, right) its magnets counted from 1 along the train; probe them before a run",
        example: "vehicle Q type=custom body car mass=2800 kg at=[0 m, 0 m, 1 m] dofs=z, body mag mass=603 kg dofs=z, spring mag car k=2e5 N/m c=5000 N*s/m, magnet mag lev poles=12",
        positional: &[],
        keys: VEHICLE_KEYS,
        clauses: VEHICLE_CLAUSES,
    },
    KindSpec {
        kind: Kind::Controller,
        help: "an electromagnet gap controller",
        example: "controller C pd kp=4000 V/m kd=2000 V*s/m r0=1 ohm",
        positional: &["type"],
        keys: CONTROLLER_KEYS,
        clauses: &[],
    },
    KindSpec {
        kind: Kind::Train,
        help: "a train of identical vehicles at a speed",
        example: "train T vehicle=sml cars=5 speed=430 km/h controller=pd",
        positional: &[],
        keys: TRAIN_KEYS,
        clauses: &[],
    },
    KindSpec {
        kind: Kind::Route,
        help: "a route: straight, circular and transition sections (comma-separated)",
        example: "route R straight 24.768 m, transition sinusoid 371.52 m to radius=3300 m cant=12 deg, circular 24.768 m radius=3300 m cant=12 deg",
        positional: &[],
        keys: ROUTE_KEYS,
        clauses: ROUTE_CLAUSES,
    },
    KindSpec {
        kind: Kind::Viaduct,
        help: "a viaduct: spans of girders with rails, bearings and piers",
        example: "viaduct V spans=5 span=24.768 m girder=sml rails=units bearings=elastic piers=10 m",
        positional: &[],
        keys: VIADUCT_KEYS,
        clauses: &[],
    },
    KindSpec {
        kind: Kind::Irregularity,
        help: "random guideway irregularities from a PSD",
        example: "irregularity I psd=sml seed=7 terms=2000 stator=1 mm",
        positional: &[],
        keys: IRREGULARITY_KEYS,
        clauses: &[],
    },
    KindSpec {
        kind: Kind::Solver,
        help: "time integration settings (one per session)",
        example: "solver dt=1e-4 s method=newmark",
        positional: &[],
        keys: SOLVER_KEYS,
        clauses: &[],
    },
    KindSpec {
        kind: Kind::Signal,
        help: "a synthetic channel made by the session (for plots, spectra and tests)",
        example: "signal S sine freq=5 Hz amplitude=2 mm duration=2 s dt=1 ms",
        positional: &["shape"],
        keys: SIGNAL_KEYS,
        clauses: &[],
    },
];

/// The key table of a kind.
pub fn spec(kind: Kind) -> &'static KindSpec {
    KINDS
        .iter()
        .find(|s| s.kind == kind)
        .expect("every kind has a spec")
}
