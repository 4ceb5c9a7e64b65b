//! Reading Fortran-style arguments and viewing column-major arrays as faer matrices.
//!
//! A column-major array `a` with leading dimension `lda` holds A(i, j) at `a[i + j·lda]`
//! (0-based), i.e. a faer view with row stride 1 and column stride `lda`.
//!
//! # References
//!
//! * E. Anderson et al., *LAPACK Users' Guide*, 3rd ed., SIAM, 1999, §5.1 (array arguments).

use core::ffi::c_char;
use core::ptr::NonNull;
use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::{MatMut, MatRef};

thread_local! {
    /// Per-thread scratch memory for faer, kept between calls: clarabel calls these
    /// routines on the same small sizes every iteration, and a fresh allocation per call
    /// cost about as much as the arithmetic. It grows to the largest request and stays.
    static SCRATCH: RefCell<(StackReq, Option<MemBuffer>)> =
        const { RefCell::new((StackReq::EMPTY, None)) };
}

/// Runs `f` with at least `req` bytes of scratch memory (reused per thread; a nested call,
/// which these routines never make, gets a fresh buffer).
pub(crate) fn with_scratch<R>(req: StackReq, f: impl FnOnce(&mut MemStack) -> R) -> R {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut slot) => {
            let (have, buf) = &mut *slot;
            let fits = buf.is_some()
                && have.size_bytes() >= req.size_bytes()
                && have.align_bytes() >= req.align_bytes();
            if !fits {
                let grown = have.or(req);
                *buf = Some(MemBuffer::new(grown));
                *have = grown;
            }
            let buf = buf.as_mut().expect("allocated just above");
            f(MemStack::new(buf))
        }
        Err(_) => f(MemStack::new(&mut MemBuffer::new(req))),
    })
}

/// Reads a character argument, upper-cased; `None` for a null pointer.
///
/// # Safety
/// `p` is null or valid for reading one byte.
pub(crate) unsafe fn read_char(p: *const c_char) -> Option<u8> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null and readable by the caller's contract.
        Some((unsafe { *p } as u8).to_ascii_uppercase())
    }
}

/// Reads a scalar argument passed by reference; `None` for a null pointer.
///
/// # Safety
/// `p` is null or valid for reading one `T`.
pub(crate) unsafe fn read<T: Copy>(p: *const T) -> Option<T> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null and readable by the caller's contract.
        Some(unsafe { *p })
    }
}

/// The `lwork` argument of a routine with a workspace query (`lwork = −1`), numbered
/// `lwork_arg` and with `work` numbered `work_arg` in the Fortran signature. Returns
/// `Err(info)` for a bad argument, `Ok(true)` when the call was a query (answered with a
/// minimal size of 1: the routines here allocate their own scratch), `Ok(false)` otherwise.
///
/// # Safety
/// `lwork` is null or readable; `work` is null or writable for one `f64`.
pub(crate) unsafe fn workspace_query(
    lwork: *const i32,
    work: *mut f64,
    lwork_arg: i32,
    work_arg: i32,
) -> Result<bool, i32> {
    match unsafe { read(lwork) } {
        Some(-1) => {
            if work.is_null() {
                return Err(-work_arg);
            }
            // SAFETY: non-null; at least one element by LAPACK's contract.
            unsafe { *work = 1.0 };
            Ok(true)
        }
        Some(v) if v >= 1 => Ok(false),
        _ => Err(-lwork_arg),
    }
}

/// Writes an output scalar if the pointer is non-null.
///
/// # Safety
/// `p` is null or valid for writing one `T`.
pub(crate) unsafe fn write<T>(p: *mut T, v: T) {
    if !p.is_null() {
        // SAFETY: non-null and writable by the caller's contract.
        unsafe { *p = v };
    }
}

/// Parses `N`/`T`/`C` (C is the conjugate transpose, equal to T for real data).
/// Returns `Some(true)` for a transpose.
pub(crate) fn parse_trans(c: Option<u8>) -> Option<bool> {
    match c {
        Some(b'N') => Some(false),
        Some(b'T' | b'C') => Some(true),
        _ => None,
    }
}

/// Parses `U`/`L`. Returns `Some(true)` for the upper triangle.
pub(crate) fn parse_uplo(c: Option<u8>) -> Option<bool> {
    match c {
        Some(b'U') => Some(true),
        Some(b'L') => Some(false),
        _ => None,
    }
}

/// True when `p` may back an array of `rows × cols` entries: non-null, or the array is empty.
pub(crate) fn usable<T>(p: *const T, rows: usize, cols: usize) -> bool {
    !p.is_null() || rows == 0 || cols == 0
}

/// Views a column-major `rows × cols` array with leading dimension `ld`.
///
/// # Safety
/// Unless the view is empty, `ptr` is non-null and every `ptr[i + j·ld]` (i < rows, j < cols)
/// is initialised and not written through any other path during `'a`; `ld ≥ rows`.
pub(crate) unsafe fn mat_ref<'a>(
    ptr: *const f64,
    rows: usize,
    cols: usize,
    ld: usize,
) -> MatRef<'a, f64> {
    let ptr = if ptr.is_null() {
        NonNull::<f64>::dangling().as_ptr()
    } else {
        ptr.cast_mut()
    };
    // SAFETY: by the caller's contract; an empty view never dereferences its pointer.
    unsafe { MatRef::from_raw_parts(ptr, rows, cols, 1, ld as isize) }
}

/// Mutable version of [`mat_ref`].
///
/// # Safety
/// As [`mat_ref`], and no other reference to those entries exists during `'a`.
pub(crate) unsafe fn mat_mut<'a>(
    ptr: *mut f64,
    rows: usize,
    cols: usize,
    ld: usize,
) -> MatMut<'a, f64> {
    let ptr = if ptr.is_null() {
        NonNull::<f64>::dangling().as_ptr()
    } else {
        ptr
    };
    // SAFETY: by the caller's contract; an empty view never dereferences its pointer.
    unsafe { MatMut::from_raw_parts_mut(ptr, rows, cols, 1, ld as isize) }
}

/// Runs a LAPACK body, turning a panic into [`crate::INTERNAL_ERROR`]; the body returns `info`.
pub(crate) fn guard_info(body: impl FnOnce() -> i32) -> i32 {
    // AssertUnwindSafe: after a panic the caller only sees `info`; the arrays it passed are in
    // an unspecified state, exactly as documented.
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(crate::INTERNAL_ERROR)
}

/// Runs a BLAS body, swallowing a panic (a BLAS routine has no way to report it).
pub(crate) fn guard_blas(body: impl FnOnce()) {
    let _ = catch_unwind(AssertUnwindSafe(body));
}

/// Converts a dimension already checked to be non-negative.
pub(crate) fn dim(v: i32) -> usize {
    usize::try_from(v).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panicking_body_becomes_internal_error_not_an_abort() {
        // The default hook prints the message; the point is that we return instead of unwinding.
        assert_eq!(
            guard_info(|| panic!("simulated bug")),
            crate::INTERNAL_ERROR
        );
        assert_eq!(guard_info(|| -3), -3);
        guard_blas(|| panic!("simulated bug"));
    }

    #[test]
    fn character_arguments_are_case_insensitive() {
        let (n, t, c, u, l) = (
            b'n' as c_char,
            b't' as c_char,
            b'c' as c_char,
            b'u' as c_char,
            b'l' as c_char,
        );
        // SAFETY: pointers to live locals.
        unsafe {
            assert_eq!(parse_trans(read_char(&n)), Some(false));
            assert_eq!(parse_trans(read_char(&t)), Some(true));
            assert_eq!(parse_trans(read_char(&c)), Some(true));
            assert_eq!(parse_uplo(read_char(&u)), Some(true));
            assert_eq!(parse_uplo(read_char(&l)), Some(false));
            assert_eq!(parse_uplo(read_char(core::ptr::null())), None);
        }
    }
}
