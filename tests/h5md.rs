//! H5MD output (feature `hdf5`), read back with an independent reader (h5py) as users would.
#![cfg(feature = "hdf5")]

use std::process::Command;

/// Runs the Python `script` with `args` (the independent reader) and fails with its output unless it passes.
fn h5py(script: &str, args: &[&str]) {
    let o = Command::new("python3").arg("-c").arg(script).args(args).output().expect("python3");
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "h5py check failed: {out}{err}");
}

#[test]
fn h5md_file_reads_back_with_h5py() {
    let out = std::env::temp_dir().join(format!("dhd-h5md-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_dhd"))
        .args(["run", "tests/data/h5md_drop.toml", "--out", out.to_str().expect("utf8")])
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = r#"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
assert list(f['h5md'].attrs['version']) == [1, 1]
assert f['h5md/creator'].attrs['name'] in (b'dhd', 'dhd')
pos = f['particles/all/position']
v = pos['value']
assert v.shape == (21, 2, 3), v.shape
assert v.maxshape[0] is None and v.chunks is not None
assert pos['value'].attrs['unit'] in (b'm', 'm')
assert list(pos['step'][:3]) == [0, 2, 4], list(pos['step'][:3])
assert abs(v[0, 0, 2] - 1.05e-3) < 1e-18
assert f['particles/all/orientation/value'].shape == (21, 2, 4)
assert f['particles/all/radius'][0] == 1e-3
assert f['observables/kinetic_translational/value'].shape == (21,)
assert 'young' in f['parameters'].attrs['scene']
assert f['parameters'].attrs['dt'] == 1e-3 and f['parameters'].attrs['steps'] == 40
c = f['contacts']
assert c['pair'].shape[1] == 2 and c['pair'].shape[0] == c['normal_force'].shape[0] > 0
assert (c['pair'][:, 1] == -1).any()   # a wall contact
print("ok")
"#;
    h5py(script, &[out.join("trajectory.h5").to_str().expect("utf8")]);
}

#[test]
fn h5md_resume_is_bit_identical() {
    let keys = ["particles/all/position/value", "particles/all/velocity/value", "particles/all/position/step"];
    resumed_equals_uninterrupted("configs/colloid_cloud.toml", 60, &keys, "cloud");
    // sticky merges change the bodies from frame to frame: their rows and offsets continue where they were cut
    let keys =
        ["bodies/offset", "bodies/members", "bodies/position", "bodies/angular_velocity", "particles/all/body/value"];
    resumed_equals_uninterrupted("configs/sticky_colloids.toml", 3000, &keys, "sticky");
}

/// A run of `scene` killed after its first checkpoint and resumed gives the same datasets `keys` (and
/// `observables/temperature_kinetic/value`) as an uninterrupted one.
fn resumed_equals_uninterrupted(scene: &str, steps: u64, keys: &[&str], name: &str) {
    let base = std::env::temp_dir().join(format!("dhd-h5md-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let args = |out: &std::path::Path| -> Vec<String> {
        let mut v: Vec<String> = ["run", scene, "--out"].iter().map(|s| s.to_string()).collect();
        v.push(out.to_str().expect("utf8").into());
        for s in [
            format!("integrator.steps={steps}"),
            format!("output.every={}", steps / 12),
            format!("output.checkpoint_every={}", steps / 6),
            "output.format=[\"xyz\", \"csv\", \"h5md\"]".to_string(),
        ] {
            v.push("--set".into());
            v.push(s);
        }
        v
    };
    let (a, b) = (base.join("a"), base.join("b"));
    let bin = env!("CARGO_BIN_EXE_dhd");
    assert!(Command::new(bin).args(args(&a)).output().expect("run").status.success());
    let mut child = Command::new(bin)
        .args(args(&b))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn");
    let t = std::time::Instant::now();
    while !b.join("checkpoint.json").exists() && t.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    std::thread::sleep(std::time::Duration::from_millis(30));
    let _ = child.kill();
    let _ = child.wait();
    let mut resume = args(&b);
    resume.push("--resume".into());
    let o = Command::new(bin).args(&resume).output().expect("resume");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = r#"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], 'r'), h5py.File(sys.argv[2], 'r')
for k in sys.argv[3:] + ['observables/temperature_kinetic/value']:
    assert a[k].shape == b[k].shape, (k, a[k].shape, b[k].shape)
    assert np.array_equal(a[k][()], b[k][()]), k
print("ok")
"#;
    let (fa, fb) = (a.join("trajectory.h5"), b.join("trajectory.h5"));
    let files = [fa.to_str().expect("utf8"), fb.to_str().expect("utf8")];
    h5py(script, &[&files[..], keys].concat());
}

/// With `stokesian` the H5MD file holds each sphere's stresslet, `(xx, yy, zz, xy, xz, yz)` in N m, equal to
/// the XYZ trajectory's `stresslet` column.
#[test]
fn h5md_holds_the_stresslets_of_stokesian() {
    let dir = std::env::temp_dir().join(format!("dhd-h5md-stresslet-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let scene = dir.join("pair.toml");
    std::fs::write(
        &scene,
        "[fluid]\nviscosity = 1e-3\n[flow]\nkind = \"shear\"\nrate = 10.0\n[hydrodynamics]\nmodel = \"stokesian\"\n\
         [integrator]\nscheme = \"overdamped\"\ndt = 1e-3\nsteps = 4\n[output]\nevery = 2\nformat = [\"xyz\", \"h5md\"]\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = 1e-6\ndensity = 1000.0\n\
         [[particles]]\nposition = [1.5e-6, 1.6e-6, 0.0]\nradius = 1e-6\ndensity = 1000.0\n",
    )
    .expect("scene");
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_dhd"))
        .args(["run", scene.to_str().expect("utf8"), "--out", out.to_str().expect("utf8")])
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = r#"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1] + '/trajectory.h5', 'r')
s = f['particles/all/stresslet/value']
assert s.shape == (3, 2, 6), s.shape
assert s.attrs['unit'] in (b'N m', 'N m')
rows = [l.split()[-6:] for l in open(sys.argv[1] + '/trajectory.xyz') if l.startswith('P ')]
xyz = np.array(rows, float).reshape(3, 2, 6)
assert np.array_equal(xyz, s[:]), (xyz, s[:])
assert abs(s[0, 0, 3]) > 0
print("ok")
"#;
    h5py(script, &[out.to_str().expect("utf8")]);
}

/// A distance-jointed dimer's H5MD file holds its body rows (`/bodies`) equal to `bodies.csv`, and every
/// sphere's body index.
#[test]
fn h5md_holds_the_bodies() {
    let out = std::env::temp_dir().join(format!("dhd-h5md-bodies-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_dhd"))
        .args(["run", "configs/settling_distance_dimer.toml", "--out", out.to_str().expect("utf8")])
        .args(["--set", "integrator.steps=60", "--set", "output.every=20", "--set"])
        .arg("output.format=[\"csv\", \"h5md\"]")
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = r#"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1] + '/trajectory.h5', 'r')
b = f['bodies']
assert list(b['offset'][:]) == [0, 1, 2, 3], list(b['offset'][:])
assert list(b['members'][:]) == [2] * 4 and list(b['joint'][:]) == [1] * 4
assert b['joint'].attrs['legend'] in (b'0 rigid, 1 distance', '0 rigid, 1 distance')
csv = np.loadtxt(sys.argv[1] + '/bodies.csv', delimiter=',', skiprows=1)
for name, cols in [('position', slice(4, 7)), ('orientation', slice(7, 11)), ('velocity', slice(11, 14)), ('angular_velocity', slice(14, 17))]:
    assert np.allclose(b[name][:], csv[:, cols], rtol=1e-14, atol=0), name
assert (f['particles/all/body/value'][:] == 0).all() and f['particles/all/body/value'].shape == (4, 2)
print("ok")
"#;
    h5py(script, &[out.to_str().expect("utf8")]);
}
