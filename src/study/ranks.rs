//! MPI ranks for studies (feature `mpi`; docs/studies.md, "Many processes"): `mpirun -np P dhd study ...`
//! gives rank `r` the shard `r/P` of the units, and rank 0 gathers every rank's units and writes the result.

use mpi::datatype::PartitionMut;
use mpi::traits::*;
use mpi::Count;

/// The MPI world of this process (finalised when dropped).
pub struct Ranks {
    universe: mpi::environment::Universe,
}

impl Ranks {
    /// Initialises MPI; `None` if it cannot (then the study runs alone).
    pub fn init() -> Option<Ranks> {
        mpi::initialize().map(|universe| Ranks { universe })
    }

    pub fn rank(&self) -> usize {
        self.universe.world().rank() as usize
    }

    pub fn size(&self) -> usize {
        self.universe.world().size() as usize
    }

    /// Every rank's `bytes`, in rank order, at rank 0 (`None` on the others).
    pub fn gather(&self, bytes: &[u8]) -> Option<Vec<Vec<u8>>> {
        let world = self.universe.world();
        let root = world.process_at_rank(0);
        let n = bytes.len() as Count;
        if world.rank() != 0 {
            root.gather_into(&n);
            root.gather_varcount_into(bytes);
            return None;
        }
        let mut counts = vec![0 as Count; world.size() as usize];
        root.gather_into_root(&n, &mut counts[..]);
        let offsets: Vec<Count> = counts.iter().scan(0, |at, &c| Some(std::mem::replace(at, *at + c))).collect();
        let mut all = vec![0u8; counts.iter().map(|&c| c as usize).sum()];
        root.gather_varcount_into_root(bytes, &mut PartitionMut::new(&mut all[..], &counts[..], &offsets[..]));
        Some(offsets.iter().zip(&counts).map(|(&o, &c)| all[o as usize..(o + c) as usize].to_vec()).collect())
    }
}
