//! The two calls of the CVODE driver that differ between SUNDIALS 6 and 7: creating the
//! context, and catching CVODE's messages instead of letting SUNDIALS print them.
//!
//! * feature `cvode` alone: the system library, SUNDIALS 6 (Debian bookworm: 6.4.1);
//! * feature `cvode-vendored`: SUNDIALS 7.1.1, compiled from the sources bundled with
//!   sundials-sys (optimized, linked statically).
//!
//! Everything else the driver calls has the same signature in both versions.

use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use sundials_sys as sun;

#[cfg(not(feature = "cvode-vendored"))]
const _: () = assert!(
    sun::SUNDIALS_VERSION_MAJOR == 6,
    "the cvode feature needs the system SUNDIALS 6 (Debian bookworm: libsundials-dev 6.4); \
     the cvode-vendored feature builds SUNDIALS 7 from bundled sources instead"
);
#[cfg(feature = "cvode-vendored")]
const _: () = assert!(
    sun::SUNDIALS_VERSION_MAJOR == 7,
    "the cvode-vendored feature expects the SUNDIALS 7 bundled with sundials-sys 0.6"
);

/// A C string as text (empty for null).
///
/// # Safety
/// `p` is null or a NUL-terminated string alive for the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// Stores `function: msg` into the `RefCell<String>` behind `store` (never unwinds into C).
///
/// # Safety
/// `store` points to a live `RefCell<String>`; the strings are null or NUL-terminated.
unsafe fn keep(store: *mut c_void, function: *const c_char, msg: *const c_char) {
    let store = &*(store as *const RefCell<String>);
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Ok(mut m) = store.try_borrow_mut() {
            *m = format!("{}: {}", text(function), text(msg));
        }
    }));
}

/// A new SUNDIALS context in `out`; returns SUNDIALS' flag (0 = success).
///
/// # Safety
/// `out` is a valid location for the context pointer.
pub(super) unsafe fn create_context(out: &mut sun::SUNContext) -> c_int {
    #[cfg(not(feature = "cvode-vendored"))]
    {
        sun::SUNContext_Create(std::ptr::null_mut(), out)
    }
    #[cfg(feature = "cvode-vendored")]
    {
        // `SUN_COMM_NULL` (no MPI) is the integer 0
        sun::SUNContext_Create(0, out)
    }
}

#[cfg(not(feature = "cvode-vendored"))]
unsafe extern "C" fn error_handler(
    _code: c_int,
    _module: *const c_char,
    function: *const c_char,
    msg: *mut c_char,
    store: *mut c_void,
) {
    keep(store, function, msg);
}

#[cfg(feature = "cvode-vendored")]
unsafe extern "C" fn error_handler(
    _line: c_int,
    function: *const c_char,
    _file: *const c_char,
    msg: *const c_char,
    _code: sun::SUNErrCode,
    store: *mut c_void,
    _ctx: sun::SUNContext,
) {
    keep(store, function, msg);
}

/// Makes CVODE's error messages go into `store` (the last one is kept) instead of stderr;
/// in SUNDIALS 7 warnings go to the logger, whose output is switched off. Returns the name
/// of the call and its flag if one fails.
///
/// # Safety
/// `ctx` and `mem` are live (`mem` created in `ctx`); `store` outlives both.
pub(super) unsafe fn capture_messages(
    ctx: sun::SUNContext,
    mem: *mut c_void,
    store: &RefCell<String>,
) -> Result<(), (&'static str, c_int)> {
    let ud = store as *const RefCell<String> as *mut c_void;
    let ok = |what: &'static str, flag: c_int| if flag == 0 { Ok(()) } else { Err((what, flag)) };
    #[cfg(not(feature = "cvode-vendored"))]
    {
        let _ = ctx;
        ok(
            "CVodeSetErrHandlerFn",
            sun::CVodeSetErrHandlerFn(mem, Some(error_handler), ud),
        )
    }
    #[cfg(feature = "cvode-vendored")]
    {
        let _ = mem;
        ok(
            "SUNContext_ClearErrHandlers",
            sun::SUNContext_ClearErrHandlers(ctx),
        )?;
        ok(
            "SUNContext_PushErrHandler",
            sun::SUNContext_PushErrHandler(ctx, Some(error_handler), ud),
        )?;
        let mut logger: sun::SUNLogger = std::ptr::null_mut();
        ok(
            "SUNContext_GetLogger",
            sun::SUNContext_GetLogger(ctx, &mut logger),
        )?;
        let off = c"".as_ptr();
        ok(
            "SUNLogger_SetWarningFilename",
            sun::SUNLogger_SetWarningFilename(logger, off),
        )?;
        ok(
            "SUNLogger_SetErrorFilename",
            sun::SUNLogger_SetErrorFilename(logger, off),
        )
    }
}
