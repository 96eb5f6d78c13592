//! Byte-level mutations of valid files: what proptest changes in them.

use super::*;

#[derive(Clone, Debug)]
pub(crate) enum Mutation {
    /// Set the byte at (position mod length).
    Set(usize, u8),
    /// Cut the file at (position mod length).
    Truncate(usize),
    /// Insert bytes at (position mod length).
    Insert(usize, Vec<u8>),
    /// Remove up to n bytes at (position mod length).
    Remove(usize, usize),
    /// Write a little-endian or big-endian u32 "interesting" value.
    Word(usize, u32, bool),
}

pub(crate) fn mutation() -> impl Strategy<Value = Mutation> {
    let interesting = prop_oneof![
        Just(0u32),
        Just(1),
        Just(0x7fff_ffff),
        Just(0xffff_ffff),
        Just(0x8000_0000),
        Just(65535),
        Just(16385),
        any::<u32>()
    ];
    prop_oneof![
        4 => (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Set(p, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16)).prop_map(|(p, v)| Mutation::Insert(p, v)),
        1 => (any::<usize>(), 1..32usize).prop_map(|(p, n)| Mutation::Remove(p, n)),
        2 => (any::<usize>(), interesting, any::<bool>()).prop_map(|(p, v, be)| Mutation::Word(p, v, be)),
    ]
}

pub(crate) fn apply(mut b: Vec<u8>, muts: &[Mutation]) -> Vec<u8> {
    for m in muts {
        if b.is_empty() {
            break;
        }
        let n = b.len();
        match m {
            Mutation::Set(p, v) => b[p % n] = *v,
            Mutation::Truncate(p) => b.truncate(p % n),
            Mutation::Insert(p, v) => {
                let at = p % n;
                b.splice(at..at, v.iter().copied());
            }
            Mutation::Remove(p, k) => {
                let at = p % n;
                let end = (at + k).min(n);
                b.drain(at..end);
            }
            Mutation::Word(p, v, be) => {
                let at = p % n;
                let bytes = if *be {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                };
                for (i, x) in bytes.iter().enumerate() {
                    if let Some(slot) = b.get_mut(at + i) {
                        *slot = *x;
                    }
                }
            }
        }
    }
    b
}
