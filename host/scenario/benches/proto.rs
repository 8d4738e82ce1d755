use std::time::Instant;
use mlua::{Lua, UserData, UserDataMethods, Function, Value, AnyUserData};

struct Persist;
impl UserData for Persist {
    fn add_methods<M: UserDataMethods<Self>>(m: &mut M) {
        m.add_method("vector", |_, _, i: usize| Ok(i as f64));
    }
}
struct Borrowed<'a>(&'a [f32]);
impl UserData for Borrowed<'_> {
    fn add_methods<M: UserDataMethods<Self>>(m: &mut M) {
        m.add_method("vector", |_, this, i: usize| Ok(this.0[i - 1] as f64));
        m.add_method("plane", |_, this, i: usize| Ok(this.0[i - 1] as f64));
        m.add_method("a", |_, this, i: usize| Ok(this.0[i - 1] as f64));
        m.add_method("b", |_, this, i: usize| Ok(this.0[i - 1] as f64));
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
    lua.load("function reward(obs, ev) return obs:vector(3) * 0.1 end
              function reward2(obs, ev) return 0.5 end
              function reward3(f) return f(3) * 0.1 end").exec().unwrap();
    let g = lua.globals();
    let reward: Function = g.get("reward").unwrap();
    let reward2: Function = g.get("reward2").unwrap();
    let reward3: Function = g.get("reward3").unwrap();
    let p = lua.create_userdata(Persist).unwrap();
    let data = vec![1.0f32; 20];
    let n = 200_000;
    time("call const (2 args)", n, || { let _: f64 = reward2.call((p.clone(), Value::Nil)).unwrap(); });
    time("call persistent method", n, || { let _: f64 = reward.call((p.clone(), Value::Nil)).unwrap(); });
    time("scope only + call const", n, || { lua.scope(|_s| { let _: f64 = reward2.call((p.clone(), Value::Nil))?; Ok(()) }).unwrap(); });
    time("scope + create_function + call", n, || {
        let d = &data[..];
        lua.scope(|s| { let f = s.create_function(move |_, i: usize| Ok(d[i-1] as f64))?; let _: f64 = reward3.call(f)?; Ok(()) }).unwrap();
    });
    time("scope + create_userdata(nonstatic) + call", n / 10, || {
        let d = &data[..];
        lua.scope(|s| { let u: AnyUserData = s.create_userdata(Borrowed(d))?; let _: f64 = reward.call((u, Value::Nil))?; Ok(()) }).unwrap();
    });
}
