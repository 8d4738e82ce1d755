use std::sync::{Arc, Mutex};
use std::time::Instant;
use mlua::{Lua, UserData, UserDataMethods, Function, Value, Table};

struct Persist(Arc<Mutex<Vec<f32>>>);
impl UserData for Persist {
    fn add_methods<M: UserDataMethods<Self>>(m: &mut M) {
        m.add_method("vector", |_, this, i: usize| Ok(this.0.lock().unwrap().get(i.wrapping_sub(1)).copied().unwrap_or(0.0) as f64));
        m.add_method("cst", |_, _, _i: usize| Ok(1.0));
    }
}

fn time(name: &str, n: u32, mut f: impl FnMut()) {
    for _ in 0..1000 { f(); }
    let t = Instant::now();
    for _ in 0..n { f(); }
    println!("{name}: {:.1} ns", t.elapsed().as_nanos() as f64 / n as f64);
}

fn main() {
    let lua = Lua::new();
    let shared = Arc::new(Mutex::new(vec![1.0f32; 20]));
    let s2 = shared.clone();
    let vf = lua.create_function(move |_, i: usize| Ok(s2.lock().unwrap().get(i.wrapping_sub(1)).copied().unwrap_or(0.0) as f64)).unwrap();
    lua.globals().set("vf", vf).unwrap();
    lua.load("function reward(obs, ev) return obs:vector(3) * 0.1 end
              function rewardc(obs, ev) return obs:cst(3) * 0.1 end
              function reward2(obs, ev) return 0.5 end
              function reward0() return 0.5 end
              function reward3(obs, ev) return vf(3) * 0.1 end
              function reward4(obs, ev) return obs.v[3] * 0.1 end
              function lualoop(n) local s = 0 for i = 1, n do s = s + i * 0.5 end return s end
              ").exec().unwrap();
    let g = lua.globals();
    let f = |n: &str| -> Function { g.get(n).unwrap() };
    let (reward, rewardc, reward2, reward0, reward3, reward4, lualoop) = (f("reward"), f("rewardc"), f("reward2"), f("reward0"), f("reward3"), f("reward4"), f("lualoop"));
    let p = lua.create_userdata(Persist(shared.clone())).unwrap();
    let t: Table = lua.create_table().unwrap();
    let v: Table = lua.create_table().unwrap();
    t.raw_set("v", &v).unwrap();
    let n = 200_000;
    time("lua loop 1000 iters", 10000, || { let _: f64 = lualoop.call(1000).unwrap(); });
    time("call const (0 args)", n, || { let _: f64 = reward0.call(()).unwrap(); });
    time("call const (2 args by ref)", n, || { let _: f64 = reward2.call((&p, Value::Nil)).unwrap(); });
    time("call const (2 args clone)", n, || { let _: f64 = reward2.call((p.clone(), Value::Nil)).unwrap(); });
    time("call ud method const", n, || { let _: f64 = rewardc.call((&p, Value::Nil)).unwrap(); });
    time("call ud method mutex", n, || { let _: f64 = reward.call((&p, Value::Nil)).unwrap(); });
    time("call global fn", n, || { let _: f64 = reward3.call((&p, Value::Nil)).unwrap(); });
    time("table update 20 + call", n, || {
        let d = shared.lock().unwrap();
        for (i, x) in d.iter().enumerate() { v.raw_set(i + 1, *x).unwrap(); }
        drop(d);
        let _: f64 = reward4.call((&t, Value::Nil)).unwrap();
    });
    let big = vec![0u8; 18*30*11]; let mut dst = vec![0u8; 18*30*11];
    time("copy 30x11x18", n, || { dst.copy_from_slice(std::hint::black_box(&big)); std::hint::black_box(&dst); });
    let big = vec![0u8; 18*64*64]; let mut dst = vec![0u8; 18*64*64];
    time("copy 64x64x18", n/10, || { dst.copy_from_slice(std::hint::black_box(&big)); std::hint::black_box(&dst); });
}
