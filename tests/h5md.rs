//! H5MD output (feature `hdf5`), read back with an independent reader (h5py) as users would.
#![cfg(feature = "hdf5")]

use std::process::Command;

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
c = f['contacts']
assert c['pair'].shape[1] == 2 and c['pair'].shape[0] == c['normal_force'].shape[0] > 0
assert (c['pair'][:, 1] == -1).any()   # a wall contact
print("ok")
"#;
    let o = Command::new("python3").args(["-c", script, out.join("trajectory.h5").to_str().expect("utf8")]).output().expect("python3");
    assert!(o.status.success(), "h5py check failed: {}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
}
