//! The tracer's rules one by one, every function against `f64`, and the compiled code
//! against the interpreter.

use num_dual::{Dual64, DualNum};

use super::{trace, Allocation, Binary, Compiled, Op, Tape, Traced, Unary};

/// The tape of `f` of two inputs traced at (0.7, -1.3).
fn tape2(f: impl Fn(Traced, Traced) -> Vec<Traced>) -> Tape {
    trace(&[0.7, -1.3], |x, out| out.extend(f(x[0], x[1])))
}

/// The operations of a tape after its inputs.
fn body(t: &Tape) -> Vec<Op> {
    t.ops()[t.inputs()..].to_vec()
}

#[test]
fn identical_operations_are_one_node_and_commutative_operands_are_ordered() {
    let t = tape2(|x, y| vec![x * y + x.sin(), y * x + x.sin(), x - y, y - x]);
    // x*y (= y*x), sin x, the sum (once), x - y, y - x.
    assert_eq!(body(&t).len(), 5, "{:?}", t.ops());
    assert_eq!(t.outputs()[0], t.outputs()[1]);
    assert_ne!(t.outputs()[2], t.outputs()[3]);
}

#[test]
fn constants_fold_and_are_not_recorded() {
    let c = Traced::constant(2.0) * Traced::constant(3.0) + Traced::constant(1.0).exp();
    assert!(c.is_constant());
    assert_eq!(c.value(), 6.0 + 1.0_f64.exp());
    let t = tape2(|x, _| vec![x * (Traced::constant(2.0) * Traced::constant(3.0))]);
    assert_eq!(body(&t), vec![Op::Const(6.0_f64.to_bits()), Op::Mul(0, 2)]);
}

#[test]
fn exact_identities_are_applied_and_nothing_else() {
    let zero = Traced::constant(0.0);
    let one = Traced::constant(1.0);
    let m1 = Traced::constant(-1.0);
    let t = tape2(|x, y| {
        vec![
            x * zero,
            zero * x,
            x * one,
            one * x,
            x + zero,
            zero + x,
            x - zero,
            x / one,
            zero / y,
            -(-x),
        ]
    });
    assert_eq!(body(&t), vec![Op::Const(0)], "{:?}", t.ops());
    assert_eq!(t.outputs()[0], 2);
    assert_eq!(&t.outputs()[2..8], &[0; 6]);
    assert_eq!(t.outputs()[9], 0);
    // 0 - x and x * -1 and x / -1 are one negation.
    let t = tape2(|x, _| vec![zero - x, x * m1, x / m1]);
    assert_eq!(body(&t), vec![Op::Neg(0)]);
    assert_eq!(t.outputs(), &[2, 2, 2]);
    // (a + b) + c is not reassociated into a + (b + c).
    let t = trace(&[1.0, 2.0, 3.0], |x, out| {
        out.extend([(x[0] + x[1]) + x[2], x[0] + (x[1] + x[2])])
    });
    assert_ne!(t.outputs()[0], t.outputs()[1]);
    // x*y + z stays a product and a sum (no fused multiply-add).
    let t = trace(&[1.0, 2.0, 3.0], |x, out| out.push(x[0] * x[1] + x[2]));
    assert_eq!(body(&t), vec![Op::Mul(0, 1), Op::Add(2, 3)]);
}

#[test]
fn only_what_the_outputs_need_is_kept() {
    let t = tape2(|x, y| {
        let _unused = (x * y).cos();
        vec![x + y]
    });
    assert_eq!(body(&t), vec![Op::Add(0, 1)]);
    assert_eq!(t.counts().functions, 0);
}

/// The bits of `x`, every NaN as one value: Rust leaves the sign and payload of a NaN
/// result unspecified (`ln(-0.42)` folded by the optimizer and computed by libm differ in
/// sign), and nothing reads them.
fn nan_free(x: f64) -> u64 {
    if x.is_nan() {
        f64::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

#[test]
fn every_function_gives_the_bits_of_f64_interpreted_and_compiled() {
    let at = [0.37, 0.81];
    for u in Unary::ALL {
        let t = trace(&at, |x, out| out.push(x[0].unary(u)));
        for allocation in [Allocation::Thorough, Allocation::Fast] {
            let code = Compiled::verified(&t, allocation).unwrap();
            for x in [0.37, 0.93, -0.42, 2.5, 1e-3] {
                let want = u.apply(x);
                let mut got = [0.0];
                code.call(&[x, 0.0], &mut got);
                let interp = t.eval(&[x, 0.0])[0];
                assert_eq!(nan_free(interp), nan_free(want), "{u:?} at {x}");
                assert_eq!(
                    nan_free(got[0]),
                    nan_free(want),
                    "{u:?} {allocation:?} at {x}"
                );
            }
        }
    }
    for k in Binary::ALL {
        let t = trace(&at, |x, out| out.push(x[0].binary(k, x[1])));
        let code = Compiled::new(&t).unwrap();
        for (x, y) in [(0.37, 0.81), (2.5, 1.7), (0.93, 3.1)] {
            let mut got = [0.0];
            code.call(&[x, y], &mut got);
            assert_eq!(got[0].to_bits(), k.apply(x, y).to_bits(), "{k:?}");
            assert_eq!(t.eval(&[x, y])[0].to_bits(), k.apply(x, y).to_bits());
        }
    }
    let t = trace(&[1.0, 2.0, 3.0], |x, out| {
        out.push(DualNum::mul_add(&x[0], x[1], x[2]))
    });
    let mut got = [0.0];
    Compiled::new(&t).unwrap().call(&[0.1, 0.2, 0.3], &mut got);
    assert_eq!(got[0].to_bits(), 0.1_f64.mul_add(0.2, 0.3).to_bits());
}

#[test]
fn the_traced_scalar_runs_generic_code_and_nested_dual_numbers() {
    // d/dx of x sin(x) / (1 + x^2) with a dual number over the traced scalar.
    fn f<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
        x * x.sin() / (D::one() + x * x) + x.sqrt().ln()
    }
    let t = trace(&[0.6], |x, out| {
        let d = f(num_dual::Dual::new(x[0], Traced::constant(1.0)));
        out.extend([d.re, d.eps]);
    });
    for x in [0.6, 1.9, 0.05] {
        let want = f(Dual64::new(x, 1.0));
        let got = t.eval(&[x]);
        assert_eq!(got[0].to_bits(), want.re.to_bits());
        assert_eq!(got[1].to_bits(), want.eps.to_bits());
    }
    // Comparisons see the trace point's value.
    let a = trace(&[2.0], |x, out| {
        assert!(x[0] > 1.0 && x[0] == 2.0);
        out.push(x[0]);
    });
    assert_eq!(a.eval(&[5.0]), vec![5.0]);
}

#[test]
#[should_panic(expected = "outside codegen::trace")]
fn a_recorded_value_outside_its_trace_is_refused() {
    let mut kept = None;
    let _ = trace(&[1.0], |x, out| {
        kept = Some(x[0]);
        out.push(x[0]);
    });
    let _ = kept.unwrap() * 2.0;
}

#[test]
fn a_sine_and_a_cosine_of_one_value_compiled_as_one_call_give_their_own_bits() {
    // sin and cos of x (one pair), of y (a pair whose cosine comes first), sin of x * y alone.
    let t = tape2(|x, y| vec![x.sin(), y.cos() * x, x.cos() + y.sin(), (x * y).sin()]);
    assert_eq!(super::jit::sin_cos_pairs(&t).len(), 4, "two pairs");
    for allocation in [Allocation::Thorough, Allocation::Fast] {
        let code = Compiled::verified(&t, allocation).unwrap();
        let mut out = [0.0; 4];
        let mut worst = 0;
        for i in 0..4000_i32 {
            // Small arguments, where the polynomial paths serve, up to large ones, where the
            // argument reduction does; both signs, and the multiples of pi / 4.
            let k = f64::from(i);
            let x = (-1.0_f64).powi(i) * 1e-6 * 1.0047_f64.powf(k);
            let y = std::f64::consts::FRAC_PI_4 * f64::from(i - 2000) + 1e-3 * k.sin();
            code.call(&[x, y], &mut out);
            let want = [x.sin(), y.cos() * x, x.cos() + y.sin(), (x * y).sin()];
            for (a, b) in out.iter().zip(&want) {
                assert_eq!(a.to_bits(), b.to_bits(), "at x = {x:e}, y = {y:e}");
            }
            worst = worst.max(x.abs().log10() as i32);
        }
        assert!(worst >= 2, "arguments up to 1e{worst} only");
    }
}
