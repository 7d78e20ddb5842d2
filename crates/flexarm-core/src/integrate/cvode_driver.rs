//! The step loop for SUNDIALS CVODE (method `adams`, `cvode` feature), with the same output,
//! statistics and failure semantics as the diffsol loop (`diffsol_driver.rs`).
//!
//! * **Method**: `CV_ADAMS` (Adams-Moulton, orders 1-12) with CVODE's default Newton
//!   iteration on a dense direct linear solver (SUNDIALS' own, or for a second-order system,
//!   [`OdeSystem::second_order`], the half-size Schur complement of `cvode_schur.rs`), the
//!   Jacobian from [`OdeSystem::jacobian`]; local error in CVODE's weighted RMS norm with weights
//!   `1 / (rtol |y_i| + atol)` (the norm of the other drivers).
//! * **Steps**: `CVode` in `CV_ONE_STEP` mode, one accepted step per call (rejected attempts are
//!   retried inside the call).
//! * **Output**: every requested time inside the step just taken is read from CVODE's own
//!   interpolating polynomial (`CVodeGetDky` with `k = 0`), so output times never shorten steps.
//! * **Stop time**: `CVodeSetStopTime` at the last output time; CVODE never evaluates `f`
//!   beyond it. **Max step**, **initial step**: `CVodeSetMaxStep`, `CVodeSetInitStep`.
//! * **Failure**: a negative CVODE flag (in words, with CVODE's own message), a step below
//!   `h_min`, a non-finite state, an `OdeSystem::check` error or `max_steps` reached end the
//!   loop with `Status::Failed`. A non-finite `f` or Jacobian is returned to CVODE as a
//!   recoverable error (it retries with a smaller step); a panic inside a callback is caught
//!   there (it must not unwind through C) and returned as an unrecoverable error.
//! * **Memory**: the right-hand side reads and writes CVODE's vectors in place as slices (no
//!   allocation, no copy); the Jacobian is written into one preallocated matrix and copied
//!   once into CVODE's. Every CVODE object is freed by a drop guard on every path.

use std::cell::RefCell;
use std::ffi::{c_int, c_long, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use nalgebra::DMatrix;
use sundials_sys as sun;

use super::cvode_context::{capture_messages, create_context};
use super::drive::{failed, Drive};
use super::options::SolverOptions;
use super::solution::{panic_message, Status};
use super::stats::SolverStats;
use super::system::OdeSystem;

/// What the callbacks see through CVODE's `user_data` pointer (shared: interior mutability).
struct UserData<'s, S: OdeSystem + ?Sized> {
    system: &'s S,
    n: usize,
    /// `OdeSystem::jacobian` writes here; copied into CVODE's matrix.
    jac: RefCell<DMatrix<f64>>,
    /// The message of a panic caught in a callback.
    panic: RefCell<Option<String>>,
    /// CVODE's last error or warning message.
    message: RefCell<String>,
}

/// `N_Vector` data as a slice of length `n`.
///
/// # Safety
/// `v` is a serial vector of length `n` alive for `'a`, not written elsewhere meanwhile.
unsafe fn slice<'a>(v: sun::N_Vector, n: usize) -> &'a [f64] {
    std::slice::from_raw_parts(sun::N_VGetArrayPointer(v), n)
}

/// `N_Vector` data as a mutable slice of length `n` (same contract as [`slice`], unaliased).
unsafe fn slice_mut<'a>(v: sun::N_Vector, n: usize) -> &'a mut [f64] {
    std::slice::from_raw_parts_mut(sun::N_VGetArrayPointer(v), n)
}

/// Return value of a callback: 0 success, 1 recoverable (CVODE retries with a smaller step),
/// -1 unrecoverable (a caught panic, recorded in `data.panic`).
fn callback_flag<S: OdeSystem + ?Sized>(
    data: &UserData<'_, S>,
    result: std::thread::Result<bool>,
) -> c_int {
    match result {
        Ok(true) => 0,
        Ok(false) => 1,
        Err(payload) => {
            if let Ok(mut p) = data.panic.try_borrow_mut() {
                *p = Some(panic_message(payload.as_ref()));
            }
            -1
        }
    }
}

unsafe extern "C" fn rhs_callback<S: OdeSystem + ?Sized>(
    t: f64,
    y: sun::N_Vector,
    ydot: sun::N_Vector,
    user_data: *mut c_void,
) -> c_int {
    let data = &*(user_data as *const UserData<'_, S>);
    let (x, dx) = (slice(y, data.n), slice_mut(ydot, data.n));
    let result = catch_unwind(AssertUnwindSafe(|| {
        data.system.rhs(t, x, dx);
        dx.iter().all(|v| v.is_finite())
    }));
    callback_flag(data, result)
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn jacobian_callback<S: OdeSystem + ?Sized>(
    t: f64,
    y: sun::N_Vector,
    _fy: sun::N_Vector,
    jac: sun::SUNMatrix,
    user_data: *mut c_void,
    _tmp1: sun::N_Vector,
    _tmp2: sun::N_Vector,
    _tmp3: sun::N_Vector,
) -> c_int {
    let data = &*(user_data as *const UserData<'_, S>);
    let n = data.n;
    let x = slice(y, n);
    // dense SUNMatrix storage is column-major with leading dimension n, like nalgebra's
    let out = std::slice::from_raw_parts_mut(sun::SUNDenseMatrix_Data(jac), n * n);
    let result = catch_unwind(AssertUnwindSafe(|| {
        let mut j = data.jac.borrow_mut();
        data.system.jacobian(t, x, &mut j);
        if j.shape() != (n, n) {
            return false;
        }
        out.copy_from_slice(j.as_slice());
        out.iter().all(|v| v.is_finite())
    }));
    callback_flag(data, result)
}

/// Owns the CVODE objects of one run and frees them on drop (null members are skipped).
struct Cvode {
    ctx: sun::SUNContext,
    mem: *mut c_void,
    y: sun::N_Vector,
    dky: sun::N_Vector,
    matrix: sun::SUNMatrix,
    solver: sun::SUNLinearSolver,
}

impl Drop for Cvode {
    fn drop(&mut self) {
        // SAFETY: every non-null member was created by the matching SUNDIALS constructor and
        // is freed once, the integrator first, the context last.
        unsafe {
            if !self.mem.is_null() {
                sun::CVodeFree(&mut self.mem);
            }
            if !self.solver.is_null() {
                sun::SUNLinSolFree(self.solver);
            }
            if !self.matrix.is_null() {
                sun::SUNMatDestroy(self.matrix);
            }
            for v in [self.y, self.dky] {
                if !v.is_null() {
                    sun::N_VDestroy(v);
                }
            }
            if !self.ctx.is_null() {
                sun::SUNContext_Free(&mut self.ctx);
            }
        }
    }
}

/// A CVODE return flag in words.
fn flag_words(flag: c_int) -> &'static str {
    let is = |c: i32| flag == c as c_int;
    if is(sun::CV_TOO_MUCH_WORK) {
        "too much work (internal step limit)"
    } else if is(sun::CV_TOO_MUCH_ACC) {
        "the tolerances are too tight for the machine precision"
    } else if is(sun::CV_ERR_FAILURE) {
        "repeated local-error test failures (or the step reached its minimum)"
    } else if is(sun::CV_CONV_FAILURE) {
        "repeated Newton convergence failures (or the step reached its minimum)"
    } else if is(sun::CV_LSETUP_FAIL) {
        "the linear solver setup (Jacobian, LU) failed"
    } else if is(sun::CV_LSOLVE_FAIL) {
        "the linear solve failed"
    } else if is(sun::CV_RHSFUNC_FAIL) {
        "the right-hand side failed unrecoverably"
    } else if is(sun::CV_FIRST_RHSFUNC_ERR) {
        "the right-hand side failed at the first call"
    } else if is(sun::CV_REPTD_RHSFUNC_ERR) {
        "repeated recoverable right-hand-side failures (non-finite f)"
    } else if is(sun::CV_UNREC_RHSFUNC_ERR) {
        "the right-hand side failed and could not recover"
    } else if is(sun::CV_NLS_FAIL) {
        "the nonlinear solver failed"
    } else if is(sun::CV_MEM_FAIL) {
        "a memory allocation failed"
    } else if is(sun::CV_ILL_INPUT) {
        "illegal input"
    } else if is(sun::CV_TOO_CLOSE) {
        "the output time is too close to the start"
    } else if is(sun::CV_BAD_T) {
        "the interpolation time is outside the last step"
    } else {
        "CVODE error"
    }
}

/// A CVODE counter (`CVodeGetNum*`) as a count; 0 if it cannot be read.
fn counter(
    mem: *mut c_void,
    get: unsafe extern "C" fn(*mut c_void, *mut c_long) -> c_int,
) -> usize {
    let mut v: c_long = 0;
    // SAFETY: `mem` is a live CVODE memory block and `v` a valid output location.
    let flag = unsafe { get(mem, &mut v) };
    if flag == 0 {
        usize::try_from(v).unwrap_or(0)
    } else {
        0
    }
}

/// Builds and configures CVODE (Adams) from `(t_out[0], x0)`; the objects go into `cv`
/// (freed by its drop on every path).
fn setup<S: OdeSystem + ?Sized>(
    cv: &mut Cvode,
    data: &UserData<'_, S>,
    x0: &[f64],
    options: &SolverOptions,
    span: [f64; 2],
) -> Result<(), String> {
    let n = x0.len();
    let len = sun::sunindextype::try_from(n).map_err(|_| format!("dimension {n} too large"))?;
    let ud = data as *const UserData<'_, S> as *mut c_void;
    let check = |what: &str, flag: c_int| {
        if flag == 0 {
            Ok(())
        } else {
            Err(format!("{what} failed: {} (flag {flag})", flag_words(flag)))
        }
    };
    let not_null = |what: &str, p: bool| {
        if p {
            Err(format!("{what} returned null"))
        } else {
            Ok(())
        }
    };
    // SAFETY: the calls follow CVODE's documented setup order; every pointer passed was
    // created just before and checked non-null; `ud` outlives `cv` (the caller declares
    // `data` first).
    unsafe {
        check("SUNContext_Create", create_context(&mut cv.ctx))?;
        cv.y = sun::N_VNew_Serial(len, cv.ctx);
        not_null("N_VNew_Serial", cv.y.is_null())?;
        cv.dky = sun::N_VNew_Serial(len, cv.ctx);
        not_null("N_VNew_Serial", cv.dky.is_null())?;
        slice_mut(cv.y, n).copy_from_slice(x0);
        cv.mem = sun::CVodeCreate(sun::CV_ADAMS as c_int, cv.ctx);
        not_null("CVodeCreate", cv.mem.is_null())?;
        let mem = cv.mem;
        capture_messages(cv.ctx, mem, &data.message).or_else(|(what, flag)| check(what, flag))?;
        check(
            "CVodeInit",
            sun::CVodeInit(mem, Some(rhs_callback::<S>), span[0], cv.y),
        )?;
        check(
            "CVodeSStolerances",
            sun::CVodeSStolerances(mem, options.rtol, options.atol),
        )?;
        check("CVodeSetUserData", sun::CVodeSetUserData(mem, ud))?;
        cv.matrix = sun::SUNDenseMatrix(len, len, cv.ctx);
        not_null("SUNDenseMatrix", cv.matrix.is_null())?;
        cv.solver = if data.system.second_order() {
            super::cvode_schur::new_solver(cv.ctx, n)
        } else {
            sun::SUNLinSol_Dense(cv.y, cv.matrix, cv.ctx)
        };
        not_null("the linear solver", cv.solver.is_null())?;
        check(
            "CVodeSetLinearSolver",
            sun::CVodeSetLinearSolver(mem, cv.solver, cv.matrix),
        )?;
        check(
            "CVodeSetJacFn",
            sun::CVodeSetJacFn(mem, Some(jacobian_callback::<S>)),
        )?;
        // the step limit is the driver's (`max_steps` over the whole run, not per call)
        check("CVodeSetMaxNumSteps", sun::CVodeSetMaxNumSteps(mem, -1))?;
        let h_max = options.max_step.unwrap_or(f64::INFINITY);
        if h_max.is_finite() {
            check("CVodeSetMaxStep", sun::CVodeSetMaxStep(mem, h_max))?;
        }
        if let Some(h0) = options.initial_step {
            let h0 = h0.min(h_max).min(span[1] - span[0]);
            check("CVodeSetInitStep", sun::CVodeSetInitStep(mem, h0))?;
        }
        check("CVodeSetStopTime", sun::CVodeSetStopTime(mem, span[1]))?;
    }
    Ok(())
}

/// Runs CVODE's Adams method from `(t_out[0], x0)` to the last output time. Returns the status and
/// the counts from CVODE's counters (no wall time).
pub(crate) fn drive_cvode<S: OdeSystem + ?Sized>(
    system: &S,
    x0: &[f64],
    options: &SolverOptions,
    d: &mut Drive<'_, '_>,
) -> (Status, SolverStats) {
    let n = x0.len();
    let (t0, t_end) = (d.t_out[0], d.t_out[d.t_out.len() - 1]);
    // declared before `cv`, so it outlives every CVODE object that points to it
    let data = UserData {
        system,
        n,
        jac: RefCell::new(DMatrix::zeros(n, n)),
        panic: RefCell::new(None),
        message: RefCell::new(String::new()),
    };
    let mut cv = Cvode {
        ctx: ptr::null_mut(),
        mem: ptr::null_mut(),
        y: ptr::null_mut(),
        dky: ptr::null_mut(),
        matrix: ptr::null_mut(),
        solver: ptr::null_mut(),
    };
    let status = match setup(&mut cv, &data, x0, options, [t0, t_end]) {
        Err(msg) => failed(t0, format!("solver setup failed: {msg}")),
        Ok(()) => step_loop(&cv, &data, t_end, d),
    };
    let mut stats = SolverStats::default();
    if !cv.mem.is_null() {
        let mem = cv.mem;
        stats.steps = counter(mem, sun::CVodeGetNumSteps);
        stats.error_test_failures = counter(mem, sun::CVodeGetNumErrTestFails);
        stats.nonlinear_failures = counter(mem, sun::CVodeGetNumNonlinSolvConvFails);
        stats.rejected_steps = stats.error_test_failures + stats.nonlinear_failures;
        stats.newton_iterations = counter(mem, sun::CVodeGetNumNonlinSolvIters);
        stats.lu_factorizations = counter(mem, sun::CVodeGetNumLinSolvSetups);
        stats.rhs_evals = counter(mem, sun::CVodeGetNumRhsEvals);
        stats.jacobian_evals = counter(mem, sun::CVodeGetNumJacEvals);
    }
    (status, stats)
}

/// The loop of one-step calls, sampling the dense output.
fn step_loop<S: OdeSystem + ?Sized>(
    cv: &Cvode,
    data: &UserData<'_, S>,
    t_end: f64,
    d: &mut Drive<'_, '_>,
) -> Status {
    match steps(cv, data, t_end, d) {
        Ok(()) => Status::Complete,
        Err(status) => status,
    }
}

/// The loop of [`step_loop`]: `Ok` when the run is complete, otherwise how it ended.
fn steps<S: OdeSystem + ?Sized>(
    cv: &Cvode,
    data: &UserData<'_, S>,
    t_end: f64,
    d: &mut Drive<'_, '_>,
) -> Result<(), Status> {
    let (mem, n) = (cv.mem, data.n);
    let mut buf = vec![0.0; n];
    let mut t = d.t_out[0];
    loop {
        d.check_step_count(counter(mem, sun::CVodeGetNumSteps), t)?;
        let mut t_new = t;
        // SAFETY: `mem` and `cv.y` are live; `t_new` is a valid output location.
        let flag = unsafe { sun::CVode(mem, t_end, cv.y, &mut t_new, sun::CV_ONE_STEP as c_int) };
        if let Some(msg) = data.panic.borrow_mut().take() {
            return Err(failed(t, format!("internal panic in the system: {msg}")));
        }
        if flag < 0 {
            let msg = data.message.borrow();
            return Err(failed(
                t,
                format!("CVODE error at t = {t} s: {} ({msg})", flag_words(flag)),
            ));
        }
        // SAFETY: `cv.y` is live with length n and not written until the next `CVode` call.
        let y = unsafe { slice(cv.y, n) };
        d.accept(data.system, t, t_new, y)?;
        let at_end = flag == sun::CV_TSTOP_RETURN as c_int || t_new >= t_end;
        d.emit(t_new, at_end, y, &mut buf, |ts, out| {
            // SAFETY: `mem`, `cv.dky` live; `ts` lies in the last step.
            let flag = unsafe { sun::CVodeGetDky(mem, ts, 0, cv.dky) };
            if flag != 0 {
                return Err(flag_words(flag).to_string());
            }
            // SAFETY: `cv.dky` is live with length n.
            out.copy_from_slice(unsafe { slice(cv.dky, n) });
            Ok(())
        })?;
        if at_end || d.all_emitted() {
            return Ok(());
        }
        d.observe_step(
            counter(mem, sun::CVodeGetNumSteps),
            t_new,
            counter(mem, sun::CVodeGetNumLinSolvSetups),
        )?;
        let mut h_next = 0.0;
        // SAFETY: `mem` is live; `h_next` is a valid output location.
        unsafe { sun::CVodeGetCurrentStep(mem, &mut h_next) };
        d.check_step_size(h_next, t_new)?;
        t = t_new;
    }
}
