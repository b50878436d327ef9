//! A stage from bytes in memory: an `ar::Resolver` that knows one asset, the bytes, and (when
//! they are a `.usdz`) the entries of the zip in them. Anything else the layer names (a
//! sublayer, a reference to another file) does not resolve, and openusd reports it as a
//! composition error.

use std::io::{self, Cursor, Read};

use openusd::ar::{self, Asset, ResolvedPath, Resolver};

/// The format of `bytes` by content, as the extension openusd picks a format by.
pub(crate) fn sniff(bytes: &[u8]) -> &'static str {
    if bytes.starts_with(b"PXR-USDC") {
        "usdc"
    } else if bytes.starts_with(b"PK\x03\x04") {
        "usdz"
    } else {
        "usda"
    }
}

/// Serves one in-memory asset under the identifier [`MemoryResolver::root`].
pub(crate) struct MemoryResolver {
    root: String,
    bytes: Vec<u8>,
}

impl MemoryResolver {
    pub fn new(bytes: &[u8]) -> Self {
        Self {
            root: format!("pelage-memory.{}", sniff(bytes)),
            bytes: bytes.to_vec(),
        }
    }

    /// The identifier to open the stage at.
    pub fn root(&self) -> &str {
        &self.root
    }

    fn is_package(&self) -> bool {
        self.root.ends_with(".usdz")
    }

    /// The entry `inner` of the zip in the bytes.
    fn entry(&self, inner: &str) -> io::Result<Vec<u8>> {
        let mut archive =
            zip::ZipArchive::new(Cursor::new(&self.bytes[..])).map_err(io::Error::other)?;
        let mut entry = archive.by_name(inner).map_err(io::Error::other)?;
        let mut out = Vec::new();
        entry.read_to_end(&mut out)?;
        Ok(out)
    }
}

impl Resolver for MemoryResolver {
    fn create_identifier(&self, asset_path: &str, anchor: Option<&ResolvedPath>) -> String {
        let asset_path = asset_path.strip_prefix("./").unwrap_or(asset_path);
        // A relative path authored in a layer of the package stays in the package.
        if let Some(anchor) = anchor.and_then(|a| a.to_str())
            && let Some((package, inner)) = ar::split_package_relative_path_outer(anchor)
            && package == self.root
            && !asset_path.starts_with('/')
            && !ar::is_package_relative_path(asset_path)
        {
            let joined = match inner.rsplit_once('/') {
                Some((dir, _)) => format!("{dir}/{asset_path}"),
                None => asset_path.to_owned(),
            };
            return ar::join_package_relative_path(package.as_str(), &joined);
        }
        asset_path.to_owned()
    }

    fn resolve(&self, asset_path: &str) -> Option<ResolvedPath> {
        if asset_path == self.root {
            return Some(ResolvedPath::new(asset_path));
        }
        let (package, inner) = ar::split_package_relative_path_outer(asset_path)?;
        (self.is_package() && package == self.root && self.entry(&inner).is_ok())
            .then(|| ResolvedPath::new(asset_path))
    }

    fn resolve_for_new_asset(&self, _asset_path: &str) -> Option<ResolvedPath> {
        None
    }

    fn open_asset(&self, resolved: &ResolvedPath) -> io::Result<Box<dyn Asset>> {
        let path = resolved.to_str().unwrap_or_default();
        if path == self.root {
            return Ok(Box::new(Cursor::new(self.bytes.clone())));
        }
        match ar::split_package_relative_path_outer(path) {
            Some((package, inner)) if self.is_package() && package == self.root => {
                Ok(Box::new(Cursor::new(self.entry(&inner)?)))
            }
            _ => Err(io::Error::new(
                io::ErrorKind::NotFound,
                format!("{path}: only the bytes given can be read from memory"),
            )),
        }
    }

    fn identity(&self) -> String {
        "pelage-curves memory".to_owned()
    }
}
