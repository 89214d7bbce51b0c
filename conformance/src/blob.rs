//! Damaged FMU-state blobs. Both layers wrap a state in the same envelope
//! (`fmi2::serialize`), whose layout is restated here from its
//! documentation rather than read from the code under test, so that a
//! change of the layout fails the suite instead of silently moving with it:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic |
//! | 2 | format version |
//! | 16 | GUID (FMI 2.0) or instantiation token (FMI 3.0) of the writer |
//! | 8 | payload length n |
//! | n | payload |
//! | 4 | CRC-32 (IEEE) of everything before it |

/// Offset of the format version.
pub const VERSION_AT: usize = 8;
/// Offset of the writer's GUID or token.
pub const GUID_AT: usize = 10;
/// Offset of the payload length.
pub const LEN_AT: usize = 26;
/// Bytes before the payload.
pub const HEADER: usize = 34;
/// Bytes after the payload.
pub const TRAILER: usize = 4;

/// CRC-32 (IEEE, reflected, as the envelope uses), computed bit by bit here
/// so that resealing a modified blob does not rely on the FMU's code.
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &byte in data {
        crc ^= byte as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// Rewrites the trailing CRC of `v` so that it matches the bytes before it.
pub fn reseal(v: &mut [u8]) {
    let body = v.len() - TRAILER;
    let crc = crc32(&v[..body]);
    v[body..].copy_from_slice(&crc.to_le_bytes());
}

/// Changes the payload length field by `delta`.
fn add_to_length(v: &mut [u8], delta: i64) {
    let len = u64::from_le_bytes(v[LEN_AT..HEADER].try_into().unwrap());
    v[LEN_AT..HEADER].copy_from_slice(&(len as i64 + delta).to_le_bytes());
}

/// One way to damage a blob, and what the refusal must say.
pub struct Damage {
    pub what: &'static str,
    pub bytes: Vec<u8>,
    /// Every one of these is in the error message.
    pub message: &'static [&'static str],
}

/// Every damage the suites try on `good`, a valid blob of the FMU under
/// test: truncations, padding, foreign magic, another format version and
/// another writer (both correctly sealed, so that only that check can
/// catch them), flipped payload and checksum bits, and a payload one byte
/// short or long with its length and checksum consistent (the envelope is
/// intact; the payload decoder must notice).
pub fn damages(good: &[u8]) -> Vec<Damage> {
    assert!(good.len() > HEADER + TRAILER, "a valid blob has a payload");
    let body = good.len() - TRAILER;
    let with = |f: &dyn Fn(&mut Vec<u8>)| {
        let mut v = good.to_vec();
        f(&mut v);
        v
    };
    vec![
        Damage {
            what: "empty",
            bytes: Vec::new(),
            message: &["truncated"],
        },
        Damage {
            what: "5 bytes",
            bytes: good[..5].to_vec(),
            message: &["truncated"],
        },
        Damage {
            what: "envelope only",
            bytes: good[..HEADER + TRAILER - 1].to_vec(),
            message: &["truncated"],
        },
        Damage {
            what: "half",
            bytes: good[..good.len() / 2].to_vec(),
            message: &["truncated"],
        },
        Damage {
            what: "one byte short",
            bytes: good[..good.len() - 1].to_vec(),
            message: &["truncated or padded"],
        },
        Damage {
            what: "one byte padded",
            bytes: with(&|v| v.push(0)),
            message: &["truncated or padded"],
        },
        Damage {
            what: "foreign magic",
            bytes: with(&|v| {
                v[0] ^= 0x20;
                reseal(v)
            }),
            message: &["magic"],
        },
        Damage {
            what: "next format version",
            bytes: with(&|v| {
                v[VERSION_AT] = v[VERSION_AT].wrapping_add(1);
                reseal(v)
            }),
            message: &["format version"],
        },
        Damage {
            what: "another FMU's GUID or token",
            bytes: with(&|v| {
                v[GUID_AT] ^= 0x5a;
                reseal(v)
            }),
            message: &["belongs to another FMU"],
        },
        Damage {
            what: "a payload bit flipped",
            bytes: with(&|v| v[HEADER] ^= 0x01),
            message: &["corrupted", "CRC-32"],
        },
        Damage {
            what: "a checksum bit flipped",
            bytes: with(&|v| v[body] ^= 0x80),
            message: &["corrupted", "CRC-32"],
        },
        Damage {
            what: "payload one byte short, sealed",
            bytes: with(&|v| {
                v.remove(body - 1);
                add_to_length(v, -1);
                reseal(v)
            }),
            message: &["serialized state"],
        },
        Damage {
            what: "payload one byte long, sealed",
            bytes: with(&|v| {
                v.insert(body, 0);
                add_to_length(v, 1);
                reseal(v)
            }),
            message: &["serialized state", "unread payload bytes"],
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check value of CRC-32/ISO-HDLC: the bit-by-bit CRC is the one
    /// the envelope uses.
    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn reseal_makes_the_checksum_match_again() {
        let mut v = b"0123456789abcdefghijklmnopqrstuvwxyz0123456789".to_vec();
        reseal(&mut v);
        let body = v.len() - TRAILER;
        assert_eq!(
            u32::from_le_bytes(v[body..].try_into().unwrap()),
            crc32(&v[..body])
        );
        v[3] ^= 1;
        assert_ne!(
            u32::from_le_bytes(v[body..].try_into().unwrap()),
            crc32(&v[..body])
        );
    }
}
