//! Bounded reading of glTF accessors (glTF 2.0 §3.6.2) from loaded buffers.
//!
//! Every read first checks, with overflow-checked arithmetic, that the accessor's last element
//! ends inside its buffer view and the view inside its buffer (§3.6.2.4: offset + stride *
//! (count - 1) + element size <= view length); only then is memory allocated, so a hostile count
//! can never cause an allocation larger than the data actually present. Integer components are
//! converted to float with the §3.11 normalisation formulas when the accessor is `normalized`.
//! Sparse accessors (§3.6.2.3) are applied on top of the base values, with the same checks.

use gltf::accessor::{DataType, Dimensions};

/// What is wrong with an accessor.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AccessorError {
    #[error("accessor {accessor}: expected {expected}, found {actual}")]
    Type {
        accessor: usize,
        expected: String,
        actual: String,
    },
    #[error(
        "accessor {accessor}: {count} elements of {element} bytes (stride {stride}) from offset {offset} need \
         {needed} bytes, but its buffer view/buffer has {available}"
    )]
    OutOfBounds {
        accessor: usize,
        count: usize,
        element: usize,
        stride: usize,
        offset: usize,
        needed: u64,
        available: u64,
    },
    #[error("accessor {accessor}: byte stride {stride} is smaller than the element size {element}")]
    Stride {
        accessor: usize,
        stride: usize,
        element: usize,
    },
    #[error(
        "accessor {accessor}: buffer view {view} refers to buffer {buffer}, which was not loaded"
    )]
    Buffer {
        accessor: usize,
        view: usize,
        buffer: usize,
    },
    #[error("accessor {accessor}: element {element} is not finite (NaN or infinity)")]
    NonFinite { accessor: usize, element: usize },
    #[error(
        "accessor {accessor}: {count} elements without a buffer view exceed the {limit}-element limit"
    )]
    TooManyZeros {
        accessor: usize,
        count: usize,
        limit: usize,
    },
    #[error("accessor {accessor}: sparse index {index} at {at} is out of range (count {count})")]
    SparseIndex {
        accessor: usize,
        at: usize,
        index: u32,
        count: usize,
    },
    #[error(
        "accessor {accessor}: {what}: {needed} bytes needed from offset {offset}, buffer view has {available}"
    )]
    SparseBounds {
        accessor: usize,
        what: &'static str,
        offset: usize,
        needed: u64,
        available: u64,
    },
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

fn dims(d: Dimensions) -> (usize, usize) {
    // (rows, columns)
    match d {
        Dimensions::Scalar => (1, 1),
        Dimensions::Vec2 => (2, 1),
        Dimensions::Vec3 => (3, 1),
        Dimensions::Vec4 => (4, 1),
        Dimensions::Mat2 => (2, 2),
        Dimensions::Mat3 => (3, 3),
        Dimensions::Mat4 => (4, 4),
    }
}

/// Byte layout of one element: matrix columns start on 4-byte boundaries (§3.6.2.4).
struct Layout {
    comp: usize,
    rows: usize,
    cols: usize,
    col_stride: usize,
    element: usize,
}

fn layout(t: DataType, d: Dimensions) -> Layout {
    let comp = component_size(t);
    let (rows, cols) = dims(d);
    let col_stride = if cols > 1 {
        (comp * rows).div_ceil(4) * 4
    } else {
        comp * rows
    };
    Layout {
        comp,
        rows,
        cols,
        col_stride,
        element: col_stride * cols,
    }
}

fn read_component(bytes: &[u8], t: DataType, normalized: bool) -> f32 {
    let b = |n: usize| -> [u8; 4] {
        let mut a = [0u8; 4];
        a[..n].copy_from_slice(&bytes[..n]);
        a
    };
    match t {
        DataType::F32 => f32::from_le_bytes(b(4)),
        DataType::U32 => u32::from_le_bytes(b(4)) as f32,
        DataType::U8 => {
            let v = bytes[0] as f32;
            if normalized { v / 255.0 } else { v }
        }
        DataType::I8 => {
            let v = bytes[0] as i8 as f32;
            if normalized { (v / 127.0).max(-1.0) } else { v }
        }
        DataType::U16 => {
            let v = u16::from_le_bytes([bytes[0], bytes[1]]) as f32;
            if normalized { v / 65535.0 } else { v }
        }
        DataType::I16 => {
            let v = i16::from_le_bytes([bytes[0], bytes[1]]) as f32;
            if normalized {
                (v / 32767.0).max(-1.0)
            } else {
                v
            }
        }
    }
}

fn read_uint(bytes: &[u8], t: DataType) -> Option<u32> {
    match t {
        DataType::U8 => Some(bytes[0] as u32),
        DataType::U16 => Some(u16::from_le_bytes([bytes[0], bytes[1]]) as u32),
        DataType::U32 => Some(u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])),
        _ => None,
    }
}

/// The checked byte range of a strided run of elements inside a view.
fn strided<'b>(
    accessor: usize,
    buffers: &'b [Vec<u8>],
    view: &gltf::buffer::View,
    offset: usize,
    count: usize,
    element: usize,
    stride: usize,
) -> Result<&'b [u8], AccessorError> {
    let buffer = view.buffer().index();
    let data = buffers.get(buffer).ok_or(AccessorError::Buffer {
        accessor,
        view: view.index(),
        buffer,
    })?;
    let oob = |needed: u64, available: u64| AccessorError::OutOfBounds {
        accessor,
        count,
        element,
        stride,
        offset,
        needed,
        available,
    };
    // The view itself must lie inside the buffer.
    let view_end = (view.offset() as u64)
        .checked_add(view.length() as u64)
        .unwrap_or(u64::MAX);
    if view_end > data.len() as u64 {
        return Err(oob(view_end, data.len() as u64));
    }
    let view_bytes = &data[view.offset()..view.offset() + view.length()];
    if count == 0 {
        return Ok(&view_bytes[0..0]);
    }
    let needed = (stride as u64)
        .checked_mul(count as u64 - 1)
        .and_then(|x| x.checked_add(element as u64))
        .and_then(|x| x.checked_add(offset as u64))
        .unwrap_or(u64::MAX);
    if needed > view_bytes.len() as u64 {
        return Err(oob(needed, view_bytes.len() as u64));
    }
    Ok(&view_bytes[offset..needed as usize])
}

/// Raw element bytes of `a` as (bytes, stride), checked; None when it has no buffer view.
fn elements<'b>(
    a: &gltf::Accessor,
    buffers: &'b [Vec<u8>],
    lay: &Layout,
) -> Result<Option<(&'b [u8], usize)>, AccessorError> {
    let Some(view) = a.view() else {
        return Ok(None);
    };
    let stride = view.stride().unwrap_or(lay.element);
    if stride < lay.element {
        return Err(AccessorError::Stride {
            accessor: a.index(),
            stride,
            element: lay.element,
        });
    }
    let bytes = strided(
        a.index(),
        buffers,
        &view,
        a.offset(),
        a.count(),
        lay.element,
        stride,
    )?;
    Ok(Some((bytes, stride)))
}

/// Limit for accessors with no buffer view (zero-filled, §3.6.2.3), which no data bounds.
fn zero_limit(buffers: &[Vec<u8>]) -> usize {
    buffers.iter().map(Vec::len).sum::<usize>().max(1 << 20)
}

fn check_shape(a: &gltf::Accessor, expected: &[Dimensions]) -> Result<(), AccessorError> {
    if expected.contains(&a.dimensions()) {
        Ok(())
    } else {
        Err(AccessorError::Type {
            accessor: a.index(),
            expected: expected
                .iter()
                .map(|d| format!("{d:?}"))
                .collect::<Vec<_>>()
                .join(" or "),
            actual: format!("{:?}", a.dimensions()),
        })
    }
}

/// Reads `a` as floats, `N` per element (N = rows * columns, matrices column-major), padding
/// VEC3 to N = 4 with `pad` when asked for 4 and the accessor is VEC3. Non-finite values are
/// an error.
pub fn read_f32<const N: usize>(
    a: &gltf::Accessor,
    buffers: &[Vec<u8>],
    shapes: &[Dimensions],
    pad: f32,
) -> Result<Vec<[f32; N]>, AccessorError> {
    check_shape(a, shapes)?;
    let lay = layout(a.data_type(), a.dimensions());
    let count = a.count();
    let normalized = a.normalized();
    let t = a.data_type();
    let decode = |e: &[u8]| -> [f32; N] {
        let mut out = [pad; N];
        let mut k = 0;
        for c in 0..lay.cols {
            for r in 0..lay.rows {
                if k < N {
                    let at = c * lay.col_stride + r * lay.comp;
                    out[k] = read_component(&e[at..], t, normalized);
                }
                k += 1;
            }
        }
        out
    };
    let mut out: Vec<[f32; N]> = match elements(a, buffers, &lay)? {
        Some((bytes, stride)) => (0..count).map(|i| decode(&bytes[i * stride..])).collect(),
        None => {
            let limit = zero_limit(buffers);
            if count > limit {
                return Err(AccessorError::TooManyZeros {
                    accessor: a.index(),
                    count,
                    limit,
                });
            }
            vec![[0.0; N]; count]
        }
    };
    if let Some(sparse) = a.sparse() {
        let (indices, values) = sparse_parts(a, &sparse, buffers, &lay)?;
        for (i, index) in indices.into_iter().enumerate() {
            out[index as usize] = decode(&values[i * lay.element..]);
        }
    }
    if let Some(element) = out.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(AccessorError::NonFinite {
            accessor: a.index(),
            element,
        });
    }
    Ok(out)
}

/// Reads an integer accessor (unsigned components only), `N` per element.
pub fn read_u32<const N: usize>(
    a: &gltf::Accessor,
    buffers: &[Vec<u8>],
    shapes: &[Dimensions],
) -> Result<Vec<[u32; N]>, AccessorError> {
    check_shape(a, shapes)?;
    let t = a.data_type();
    if !matches!(t, DataType::U8 | DataType::U16 | DataType::U32) {
        return Err(AccessorError::Type {
            accessor: a.index(),
            expected: "unsigned byte, short or int components".into(),
            actual: format!("{t:?}"),
        });
    }
    let lay = layout(t, a.dimensions());
    let decode = |e: &[u8]| -> [u32; N] {
        let mut out = [0u32; N];
        for (r, o) in out.iter_mut().enumerate().take(lay.rows) {
            *o = read_uint(&e[r * lay.comp..], t).unwrap_or(0);
        }
        out
    };
    let count = a.count();
    let mut out: Vec<[u32; N]> = match elements(a, buffers, &lay)? {
        Some((bytes, stride)) => (0..count).map(|i| decode(&bytes[i * stride..])).collect(),
        None => {
            let limit = zero_limit(buffers);
            if count > limit {
                return Err(AccessorError::TooManyZeros {
                    accessor: a.index(),
                    count,
                    limit,
                });
            }
            vec![[0; N]; count]
        }
    };
    if let Some(sparse) = a.sparse() {
        let (indices, values) = sparse_parts(a, &sparse, buffers, &lay)?;
        for (i, index) in indices.into_iter().enumerate() {
            out[index as usize] = decode(&values[i * lay.element..]);
        }
    }
    Ok(out)
}

/// Checked sparse indices (all below the accessor's count) and the packed value bytes.
fn sparse_parts<'b>(
    a: &gltf::Accessor,
    sparse: &gltf::accessor::sparse::Sparse,
    buffers: &'b [Vec<u8>],
    lay: &Layout,
) -> Result<(Vec<u32>, &'b [u8]), AccessorError> {
    use gltf::accessor::sparse::IndexType;
    let accessor = a.index();
    let n = sparse.count();
    let idx = sparse.indices();
    let isize = match idx.index_type() {
        IndexType::U8 => 1,
        IndexType::U16 => 2,
        IndexType::U32 => 4,
    };
    let itype = match idx.index_type() {
        IndexType::U8 => DataType::U8,
        IndexType::U16 => DataType::U16,
        IndexType::U32 => DataType::U32,
    };
    let take = |what: &'static str, view: gltf::buffer::View, offset: usize, size: usize| {
        let buffer = view.buffer().index();
        let data = buffers.get(buffer).ok_or(AccessorError::Buffer {
            accessor,
            view: view.index(),
            buffer,
        })?;
        let start = (view.offset() as u64)
            .checked_add(offset as u64)
            .unwrap_or(u64::MAX);
        let needed = (n as u64).checked_mul(size as u64).unwrap_or(u64::MAX);
        let view_end = (view.offset() as u64)
            .saturating_add(view.length() as u64)
            .min(data.len() as u64);
        let end = start.saturating_add(needed);
        if end > view_end || offset as u64 > view.length() as u64 {
            let available = view.length() as u64;
            return Err(AccessorError::SparseBounds {
                accessor,
                what,
                offset,
                needed,
                available,
            });
        }
        Ok(&data[start as usize..end as usize])
    };
    let ibytes = take("sparse indices", idx.view(), idx.offset(), isize)?;
    let vals = sparse.values();
    let vbytes = take("sparse values", vals.view(), vals.offset(), lay.element)?;
    let count = a.count();
    let mut indices = Vec::with_capacity(n);
    for at in 0..n {
        let index = read_uint(&ibytes[at * isize..], itype).unwrap_or(0);
        if index as usize >= count {
            return Err(AccessorError::SparseIndex {
                accessor,
                at,
                index,
                count,
            });
        }
        indices.push(index);
    }
    Ok((indices, vbytes))
}
