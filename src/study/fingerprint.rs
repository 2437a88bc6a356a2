//! Stable fingerprints of cases and studies: the same model gives the same hex string on
//! every machine, thread count and run, so a resumed study can reuse finished cases and a
//! merge can tell whether shard tables belong to one study.
//!
//! FNV-1a (64 bit) over the model's JSON (serde_json writes each `f64` in its shortest
//! round-trip form, so equal models give equal bytes). Not cryptographic: it guards
//! against mix-ups, not against forgery.

use super::{Study, StudyCase};

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    fnv1a_more(FNV_OFFSET, bytes)
}

/// FNV-1a continued from `hash` over `bytes`: the hash of a text given in pieces.
fn fnv1a_more(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| (h ^ b as u64).wrapping_mul(FNV_PRIME))
}

/// Fingerprint of what a case computes: its model and the vtb version that computes it.
pub fn case_fingerprint(case: &StudyCase) -> String {
    format!("{:016x}", case.fingerprint)
}

/// Fingerprint of the expanded study: its parameter columns and, per case in order, its
/// index, name, values and model. Bounds and the description are not part of it.
pub fn study_fingerprint(study: &Study) -> String {
    // The text is hashed line by line, not built whole: at the case limit it is 15 MB.
    let mut hash = fnv1a(format!("columns {:?}\n", study.columns).as_bytes());
    for c in &study.cases {
        let values: Vec<String> = c.values().iter().map(|v| v.as_ref().map_or("-".into(), |v| v.to_string())).collect();
        hash = fnv1a_more(hash, format!("{} {} {:?} {}\n", c.index, c.name(), values, case_fingerprint(c)).as_bytes());
    }
    format!("{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // Reference values: the FNV authors' test suite (isthe.com/chongo/tech/comp/fnv).
        assert_eq!(fnv1a(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x85944171f73967e8);
        assert_eq!(fnv1a_more(fnv1a(b"foo"), b"bar"), 0x85944171f73967e8, "in pieces");
    }
}
