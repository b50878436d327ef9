//! Loading glTF buffers (glTF 2.0 §3.6.1) — the GLB binary chunk, base64 data URIs and external
//! files next to the asset — with their declared `byteLength` checked against the data that
//! is actually there, and external references confined to the asset's own folder.

use std::path::{Component, Path, PathBuf};

/// A buffer or image reference that cannot be resolved.
#[derive(Debug, thiserror::Error)]
pub enum UriError {
    /// A relative path that leaves the asset's folder: an absolute path, a `..` component, or a
    /// symbolic link leading out.
    #[error("uri {uri:?} points outside the asset's folder")]
    Outside {
        /// The URI as given.
        uri: String,
    },
    /// A URI with a scheme other than `data:` (`http:`, `file:`, a Windows drive letter).
    #[error("uri {uri:?} uses an unsupported scheme (only data: URIs and relative paths are read)")]
    Scheme {
        /// The URI as given.
        uri: String,
    },
    /// A base64 `data:` URI whose payload does not decode.
    #[error("data uri is not valid base64 ({reason})")]
    Base64 {
        /// Why: a character outside the alphabet, data after padding, or truncated.
        reason: &'static str,
    },
    /// A `data:` URI without `;base64` before its comma (or without a comma).
    #[error("data uri is not base64-encoded")]
    NotBase64,
    /// An external file (or the asset's folder) that cannot be opened or read.
    #[error("external file {path}: {source}")]
    File {
        /// The file, joined to the asset's folder.
        path: PathBuf,
        /// Why it cannot be read.
        source: std::io::Error,
    },
    /// An external file larger than [`ImportOptions::max_file_bytes`](super::ImportOptions).
    #[error("external file {path} is {size} bytes, larger than the {limit}-byte limit")]
    FileTooLarge {
        /// The file, joined to the asset's folder.
        path: PathBuf,
        /// Its size, in bytes.
        size: u64,
        /// The limit, in bytes.
        limit: u64,
    },
}

/// Decodes standard base64 (RFC 4648 §4), ignoring whitespace; padding optional.
pub fn decode_base64(text: &str) -> Result<Vec<u8>, UriError> {
    fn value(c: u8) -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return None,
        } as u32)
    }
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    let mut padding = false;
    for &c in text.as_bytes() {
        if c.is_ascii_whitespace() {
            continue;
        }
        if c == b'=' {
            padding = true;
            continue;
        }
        if padding {
            return Err(UriError::Base64 {
                reason: "data after padding",
            });
        }
        let v = value(c).ok_or(UriError::Base64 {
            reason: "character outside the alphabet",
        })?;
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits >= 6 {
        return Err(UriError::Base64 {
            reason: "truncated",
        });
    }
    Ok(out)
}

/// Undoes %XX escapes (glTF URIs are RFC 3986 references).
fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%'
            && i + 2 < b.len()
            && let Some(v) = std::str::from_utf8(&b[i + 1..i + 3])
                .ok()
                .and_then(|h| u8::from_str_radix(h, 16).ok())
        {
            out.push(v);
            i += 3;
            continue;
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The bytes a URI refers to: a `data:` URI decoded, or a relative path under `base` read with
/// at most `limit` bytes.
pub fn load_uri(uri: &str, base: &Path, limit: u64) -> Result<Vec<u8>, UriError> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, data) = rest.split_once(',').ok_or(UriError::NotBase64)?;
        if !header.ends_with(";base64") {
            return Err(UriError::NotBase64);
        }
        return decode_base64(data);
    }
    // A scheme is letters then ':' before any '/'; Windows drive letters fall in here too.
    if let Some(colon) = uri.find(':')
        && !uri[..colon].contains('/')
    {
        return Err(UriError::Scheme { uri: uri.into() });
    }
    let rel = PathBuf::from(percent_decode(uri));
    if rel
        .components()
        .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
    {
        return Err(UriError::Outside { uri: uri.into() });
    }
    let path = base.join(&rel);
    let file_err = |source| UriError::File {
        path: path.clone(),
        source,
    };
    // Symbolic links may still lead out: compare canonical paths.
    let canon = path.canonicalize().map_err(file_err)?;
    let canon_base = base.canonicalize().map_err(|source| UriError::File {
        path: base.into(),
        source,
    })?;
    if !canon.starts_with(&canon_base) {
        return Err(UriError::Outside { uri: uri.into() });
    }
    let size = std::fs::metadata(&canon).map_err(file_err)?.len();
    if size > limit {
        return Err(UriError::FileTooLarge { path, size, limit });
    }
    std::fs::read(&canon).map_err(file_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trip() {
        assert_eq!(decode_base64("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(decode_base64("aGVsbG8").unwrap(), b"hello");
        assert_eq!(decode_base64("").unwrap(), b"");
        assert!(decode_base64("a").is_err());
        assert!(decode_base64("a$==").is_err());
    }

    #[test]
    fn uris_cannot_escape_the_folder() {
        let dir = tempfile::tempdir().unwrap();
        for uri in [
            "../x.bin",
            "/etc/passwd",
            "a/../../x.bin",
            "%2e%2e/x.bin",
            "http://example.com/x.bin",
            "C:/x",
        ] {
            let e = load_uri(uri, dir.path(), 1 << 20).unwrap_err();
            assert!(
                matches!(e, UriError::Outside { .. } | UriError::Scheme { .. }),
                "{uri}: {e}"
            );
        }
        std::fs::write(dir.path().join("a b.bin"), b"xy").unwrap();
        assert_eq!(load_uri("a%20b.bin", dir.path(), 1 << 20).unwrap(), b"xy");
        assert!(matches!(
            load_uri("a%20b.bin", dir.path(), 1),
            Err(UriError::FileTooLarge { .. })
        ));
        assert!(matches!(
            load_uri("missing.bin", dir.path(), 1),
            Err(UriError::File { .. })
        ));
    }
}
