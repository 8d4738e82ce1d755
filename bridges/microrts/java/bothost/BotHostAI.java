package bothost;

import java.io.File;
import java.net.ServerSocket;
import java.util.ArrayList;
import java.util.List;

import ai.core.AI;
import ai.core.AIWithComputationBudget;
import ai.core.ParameterSpecification;
import ai.socket.SocketAI;
import rts.GameState;
import rts.PlayerAction;
import rts.units.UnitTypeTable;

/**
 * A microRTS AI for competition packaging: it starts {@code bot-host serve} as a child process
 * on a free local port and relays every call to it through the standard socket protocol (an
 * inner {@link SocketAI}). The bot-host binary, the agent and the budget come from, in order,
 * the system properties {@code bothost.bin}, {@code bothost.agent} and {@code bothost.budget},
 * the environment variables {@code BOT_HOST_BIN}, {@code BOT_HOST_AGENT} and
 * {@code BOT_HOST_BUDGET}, or the defaults {@code bot-host} (on PATH), {@code best} and 100 ms.
 */
public class BotHostAI extends AIWithComputationBudget {
    private final UnitTypeTable utt;
    private Process child;
    private SocketAI relay;

    public BotHostAI(UnitTypeTable utt) throws Exception {
        super(setting("bothost.budget", "BOT_HOST_BUDGET", 100), -1);
        this.utt = utt;
        start();
    }

    private static String setting(String prop, String env, String dflt) {
        String v = System.getProperty(prop);
        if (v == null) v = System.getenv(env);
        return v == null ? dflt : v;
    }

    private static int setting(String prop, String env, int dflt) {
        return Integer.parseInt(setting(prop, env, Integer.toString(dflt)));
    }

    private void start() throws Exception {
        int port;
        try (ServerSocket probe = new ServerSocket(0)) {
            port = probe.getLocalPort();
        }
        String bin = setting("bothost.bin", "BOT_HOST_BIN", "bot-host");
        String agent = setting("bothost.agent", "BOT_HOST_AGENT", "best");
        ProcessBuilder pb = new ProcessBuilder(bin, "serve", "--plugin", "microrts", "--agent", agent,
                "--port", Integer.toString(port));
        pb.redirectOutput(ProcessBuilder.Redirect.DISCARD);
        pb.redirectError(ProcessBuilder.Redirect.INHERIT);
        child = pb.start();
        final Process p = child;
        Runtime.getRuntime().addShutdownHook(new Thread(p::destroy));
        long deadline = System.currentTimeMillis() + 20000;
        Exception last = null;
        while (System.currentTimeMillis() < deadline) {
            if (!child.isAlive()) {
                throw new Exception("bot-host serve exited with " + child.exitValue());
            }
            try {
                relay = new SocketAI(TIME_BUDGET, -1, "127.0.0.1", port, SocketAI.LANGUAGE_JSON, utt);
                return;
            } catch (Exception e) {
                last = e;
                Thread.sleep(50);
            }
        }
        child.destroy();
        throw new Exception("bot-host serve did not listen on port " + port + " within 20 s", last);
    }

    @Override
    public void reset() {
        relay.reset();
    }

    @Override
    public PlayerAction getAction(int player, GameState gs) throws Exception {
        return relay.getAction(player, gs);
    }

    @Override
    public void preGameAnalysis(GameState gs, long milliseconds) throws Exception {
        relay.preGameAnalysis(gs, milliseconds);
    }

    @Override
    public void preGameAnalysis(GameState gs, long milliseconds, String readWriteFolder) throws Exception {
        relay.preGameAnalysis(gs, milliseconds, readWriteFolder);
    }

    @Override
    public void gameOver(int winner) throws Exception {
        relay.gameOver(winner);
    }

    @Override
    public AI clone() {
        try {
            return new BotHostAI(utt);
        } catch (Exception e) {
            throw new RuntimeException(e);
        }
    }

    @Override
    public List<ParameterSpecification> getParameters() {
        return new ArrayList<>();
    }

    /** The bot-host binary this AI would start (for diagnostics). */
    public static File binary() {
        return new File(setting("bothost.bin", "BOT_HOST_BIN", "bot-host"));
    }
}
