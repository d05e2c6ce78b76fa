// build/bin/sim: the ODE world of a scene as the arm's and the gripper's CAN
// nodes. A thin main over sim_world (physics), sim_node (protocol),
// sim_can (socket), sim_lcm (telemetry) and sim_report (exit report).
// Usage: see usage() and sim/README.md.
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "scene/scene.hpp"
#include "sig/sig_stop.h"
#include "sim_can.hpp"
#include "sim_lcm.hpp"
#include "sim_node.hpp"
#include "sim_perturb.hpp"
#include "sim_report.hpp"
#include "sim_world.hpp"

namespace {

const int EXIT_RUNTIME = 1;  // bus or file error while running
const int EXIT_USAGE = 2;    // bad arguments or scene
const int EXIT_BLOWUP = 3;   // the physics left the physical (World::blowup): no result

const int DEFAULT_RCVBUF_BYTES = 4 << 20;     // socket receive buffer asked for [bytes]
const double MAX_POLL_WAIT_S = 0.1;           // longest sleep between wall-clock duties [s]
const double REALTIME_MAX_LAG_S = 0.1;        // real time: further behind than this, skip ahead [s]

struct Options {
    std::string scene;
    std::string can;           // interface; empty with --no-can
    bool no_can = false;
    bool lockstep = false;
    int rate_hz = 500;
    std::string report;
    std::string lcm_url;
    double duration_s = 0;     // sim time; 0 = until stopped
    double settle_s = 1.0;     // sim time after end of plan
    bool exit_at_end = true;
    double exit_after_loss_s = 0;  // wall time after the executive is lost; 0 = never
    double gripper_width_m = -1;
    bool emcy_on_contact = false;
    int rcvbuf = DEFAULT_RCVBUF_BYTES;
    double heartbeat_timeout_s = -1;  // executive lost after [s]; < 0: per mode (below)
    bool quiet = false;
    double perturb_mm = -1, perturb_deg = 0;   // --perturb-starts MM DEG (< 0: none)
    uint64_t seed = 1;                         // --seed N
    double obs_noise_mm = 0, obs_noise_deg = 0; // --obs-noise MM DEG: camera sigmas on PIECE_OBSERVATIONS
    sim::ModelPerturbation model;              // --perturb-cells/-friction/-mass/-grip-force (bounds < 0: none)
};

void usage(FILE *f)
{
    fprintf(f,
            "usage: sim SCENE --can IFACE [--lockstep] [--rate HZ] [--report FILE] [--lcm URL]\n"
            "           [--duration S] [--settle S] [--no-exit-at-end] [--exit-after-loss S]\n"
            "           [--gripper-width M] [--emcy-on-contact] [--rcvbuf BYTES]\n"
            "           [--heartbeat-timeout-ms MS] [--perturb-starts MM DEG] [--perturb-cells MM]\n"
            "           [--perturb-friction LO HI] [--perturb-mass FRAC] [--perturb-grip-force FRAC]\n"
            "           [--obs-noise MM DEG] [--seed N] [--quiet]\n"
            "       sim SCENE --no-can [--duration S] [--report FILE] [--lcm URL]\n"
            "  SCENE may also be given as --scene SCENE.\n"
            "  --can IFACE        be the ARM (2) and GRIPPER (3) nodes on this SocketCAN interface\n"
            "  --no-can           no bus: the arm holds its home pose (benchmarks, report checks)\n"
            "  --lockstep         one executive tick of physics per SYNC frame, then feedback\n"
            "                     (default: real time, physics paced by the wall clock)\n"
            "  --rate HZ          the executive's tick rate (default 500; must divide 1000)\n"
            "  --report FILE      JSON report written at exit (temp file + rename)\n"
            "  --lcm URL          publish SIM_JOINT_STATE, SIM_PIECE_POSES, PIECE_OBSERVATIONS, SIM_STATUS (e.g.\n"
            "                     'udpm://239.255.76.67:7667?ttl=0'); default: no LCM\n"
            "  --duration S       stop after S seconds of sim time (default: until a signal or\n"
            "                     the end of the plan)\n"
            "  --settle S         after the end of the plan, run S more seconds of physics before\n"
            "                     the report (default 1)\n"
            "  --no-exit-at-end   keep running after the end of the plan\n"
            "  --exit-after-loss S  exit S wall seconds after the executive's heartbeat was lost\n"
            "                     (default: never; the nodes hold)\n"
            "  --gripper-width M  opening before the first setpoint (default: width_max)\n"
            "  --emcy-on-contact  send EMCY COLLISION (0xFF01) on each unplanned contact\n"
            "  --rcvbuf BYTES     socket receive buffer (default 4 MiB, SO_RCVBUFFORCE)\n"
            "  --heartbeat-timeout-ms MS  the executive is lost after MS without its heartbeat\n"
            "                     (default: the protocol's 350 in real time, 2000 in lockstep)\n"
            "  --perturb-starts MM DEG  the truth apart from the scene: every piece's start moved on\n"
            "                     the table by up to MM mm and turned about the vertical by up to DEG\n"
            "                     degrees, uniform per piece, seeded by --seed N (default 1); in the report\n"
            "  --perturb-cells MM  model error: each piece's cells grown by [-MM, MM] mm (e.g. 0.1)\n"
            "  --perturb-friction LO HI  each piece's friction coefficient in [LO, HI]\n"
            "  --perturb-mass FRAC  each piece's mass x (1 + [-FRAC, FRAC]) (e.g. 0.2)\n"
            "  --perturb-grip-force FRAC  squeeze applied = commanded x (1 + [-FRAC, FRAC]) (e.g. 0.1)\n"
            "                     (all uniform, seeded by --seed, each its own stream; in the report)\n"
            "  --obs-noise MM DEG  Gaussian noise on PIECE_OBSERVATIONS: sigma MM mm along base x y z,\n"
            "                     DEG degrees about base x y z, a fresh draw per observation, seeded by\n"
            "                     --seed; the sigmas are in the message and the report\n"
            "Exit status: 0 done (report written), 1 bus/file error, 2 bad arguments or scene,\n"
            "3 the simulation blew up (no result).\n");
}

bool parse_double(const char *s, double *out)
{
    char *end = nullptr;
    errno = 0;
    const double v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v)) return false;
    *out = v;
    return true;
}

bool parse_int(const char *s, int *out)
{
    char *end = nullptr;
    errno = 0;
    const long v = strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < -2147483647L || v > 2147483647L) return false;
    *out = (int)v;
    return true;
}

// Returns -1 to continue, else an exit status.
int parse_args(int argc, char **argv, Options &o)
{
    for (int i = 1; i < argc; i++) {
        const std::string a = argv[i];
        auto need = [&](const char *what) -> const char * {
            if (i + 1 >= argc) {
                fprintf(stderr, "sim: %s needs %s\n", a.c_str(), what);
                return nullptr;
            }
            return argv[++i];
        };
        auto num = [&](double *dst, double lo) -> bool {
            const char *v = need("a number");
            if (!v) return false;
            if (!parse_double(v, dst) || *dst < lo) {
                fprintf(stderr, "sim: %s %s: expected a number >= %g\n", a.c_str(), v, lo);
                return false;
            }
            return true;
        };
        if (a == "-h" || a == "--help") {
            usage(stdout);
            return 0;
        } else if (a == "--scene") {
            const char *v = need("a file");
            if (!v) return EXIT_USAGE;
            o.scene = v;
        } else if (a == "--can") {
            const char *v = need("an interface");
            if (!v) return EXIT_USAGE;
            o.can = v;
        } else if (a == "--no-can") {
            o.no_can = true;
        } else if (a == "--lockstep") {
            o.lockstep = true;
        } else if (a == "--rate") {
            const char *v = need("a rate in Hz");
            if (!v) return EXIT_USAGE;
            if (!parse_int(v, &o.rate_hz) || o.rate_hz <= 0 || 1000 % o.rate_hz != 0) {
                fprintf(stderr, "sim: --rate %s: expected a positive integer dividing 1000 (physics runs at 1 kHz)\n", v);
                return EXIT_USAGE;
            }
        } else if (a == "--report") {
            const char *v = need("a file");
            if (!v) return EXIT_USAGE;
            o.report = v;
        } else if (a == "--lcm") {
            const char *v = need("a URL");
            if (!v) return EXIT_USAGE;
            o.lcm_url = v;
        } else if (a == "--duration") {
            if (!num(&o.duration_s, 0)) return EXIT_USAGE;
        } else if (a == "--settle") {
            if (!num(&o.settle_s, 0)) return EXIT_USAGE;
        } else if (a == "--no-exit-at-end") {
            o.exit_at_end = false;
        } else if (a == "--exit-after-loss") {
            if (!num(&o.exit_after_loss_s, 0)) return EXIT_USAGE;
        } else if (a == "--gripper-width") {
            if (!num(&o.gripper_width_m, 0)) return EXIT_USAGE;
        } else if (a == "--emcy-on-contact") {
            o.emcy_on_contact = true;
        } else if (a == "--rcvbuf") {
            const char *v = need("a size in bytes");
            if (!v) return EXIT_USAGE;
            if (!parse_int(v, &o.rcvbuf) || o.rcvbuf < 1024) {
                fprintf(stderr, "sim: --rcvbuf %s: expected an integer >= 1024\n", v);
                return EXIT_USAGE;
            }
        } else if (a == "--heartbeat-timeout-ms") {
            double ms = 0;
            if (!num(&ms, 1)) return EXIT_USAGE;
            o.heartbeat_timeout_s = ms / 1000.0;
        } else if (a == "--quiet") {
            o.quiet = true;
        } else if (a == "--perturb-starts") {
            if (!num(&o.perturb_mm, 0) || !num(&o.perturb_deg, 0)) return EXIT_USAGE;
        } else if (a == "--perturb-cells") {
            if (!num(&o.model.cell_m, 0)) return EXIT_USAGE;
            o.model.cell_m *= 1e-3;
        } else if (a == "--perturb-friction") {
            if (!num(&o.model.mu_lo, 0) || !num(&o.model.mu_hi, o.model.mu_lo)) return EXIT_USAGE;
        } else if (a == "--perturb-mass") {
            if (!num(&o.model.mass_frac, 0)) return EXIT_USAGE;
        } else if (a == "--perturb-grip-force") {
            if (!num(&o.model.grip_force_frac, 0)) return EXIT_USAGE;
        } else if (a == "--obs-noise") {
            if (!num(&o.obs_noise_mm, 0) || !num(&o.obs_noise_deg, 0)) return EXIT_USAGE;
        } else if (a == "--seed") {
            double s = 0;
            if (!num(&s, 0)) return EXIT_USAGE;
            o.seed = (uint64_t)s;
        } else if (!a.empty() && a[0] == '-') {
            fprintf(stderr, "sim: unknown option %s (see --help)\n", a.c_str());
            return EXIT_USAGE;
        } else if (o.scene.empty()) {
            o.scene = a;
        } else {
            fprintf(stderr, "sim: unexpected argument %s (scene already given: %s)\n", a.c_str(), o.scene.c_str());
            return EXIT_USAGE;
        }
    }
    if (o.scene.empty()) {
        fprintf(stderr, "sim: no scene file given\n");
        usage(stderr);
        return EXIT_USAGE;
    }
    if (o.can.empty() && !o.no_can) {
        fprintf(stderr, "sim: --can IFACE is required (or --no-can)\n");
        return EXIT_USAGE;
    }
    if (!o.can.empty() && o.no_can) {
        fprintf(stderr, "sim: --can and --no-can exclude each other\n");
        return EXIT_USAGE;
    }
    if (o.no_can && o.duration_s <= 0) {
        fprintf(stderr, "sim: --no-can needs --duration S (nothing else would end the run)\n");
        return EXIT_USAGE;
    }
    return -1;
}

double wall_now_s()
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

struct Telemetry : sim::TickHook {
    sim::LcmPublisher *lcm = nullptr;
    const sim::World *world = nullptr;
    const sim::Node *node = nullptr;
    int mode = 0;
    void after_tick() override
    {
        if (lcm) lcm->update(*world, node, mode, wall_now_s());
    }
};

}  // namespace

int main(int argc, char **argv)
{
    Options o;
    const int prc = parse_args(argc, argv, o);
    if (prc >= 0) return prc;

    scene::Scene sc;
    try {
        sc = scene::load(o.scene);
    } catch (const scene::SceneError &e) {
        fprintf(stderr, "sim: %s\n", e.what());
        return EXIT_USAGE;
    } catch (const std::exception &e) {
        fprintf(stderr, "sim: %s: %s\n", o.scene.c_str(), e.what());
        return EXIT_USAGE;
    }
    sim::StartPerturbation perturb;
    if (o.perturb_mm >= 0) {   // the truth differs from the scene the planner saw
        perturb.max_m = o.perturb_mm * 1e-3;
        perturb.max_rad = o.perturb_deg * M_PI / 180.0;
        perturb.seed = o.seed;
        sim::perturb_starts(sc, perturb);
    }
    if (o.gripper_width_m > sc.gripper.width_max_m) {
        fprintf(stderr, "sim: --gripper-width %g exceeds the scene's gripper width_max %g\n", o.gripper_width_m,
                sc.gripper.width_max_m);
        return EXIT_USAGE;
    }

    // SIGPIPE ignored: a write to an fd: link whose peer has left fails with
    // EPIPE (reported) instead of killing the sim before its report.
    if (sig_stop_install(SIG_STOP_IGNORE_SIGPIPE) != 0) {
        perror("sim: sigaction");
        return EXIT_RUNTIME;
    }

    std::unique_ptr<sim::World> world;
    sim::WorldParams wparams;
    try {
        const double w0 = o.gripper_width_m >= 0 ? o.gripper_width_m : sc.gripper.width_max_m;
        o.model.seed = o.seed;
        if (o.model.any()) sim::perturb_model(sc, o.model, wparams);
        world.reset(new sim::World(sc, wparams, w0));
    } catch (const std::exception &e) {
        fprintf(stderr, "sim: %s: %s\n", o.scene.c_str(), e.what());
        return EXIT_USAGE;
    }
    sim::World &w = *world;

    sim::LcmPublisher lcm;
    if (!o.lcm_url.empty()) {
        const std::string err = lcm.open(o.lcm_url);
        if (!err.empty()) {
            fprintf(stderr, "sim: %s\n", err.c_str());
            return EXIT_USAGE;
        }
        sim::ObservationNoise noise;
        noise.pos_m = o.obs_noise_mm * 1e-3;
        noise.rot_rad = o.obs_noise_deg * M_PI / 180.0;
        sim::observation_noise_seed(noise, o.seed);
        lcm.set_observation_noise(noise);
    }

    const double wall0 = wall_now_s();
    sim::CanSocket sock;
    std::unique_ptr<sim::Node> node;
    Telemetry tele;
    tele.lcm = o.lcm_url.empty() ? nullptr : &lcm;
    tele.world = &w;
    tele.mode = o.lockstep ? 2 : 1;
    if (!o.no_can) {
        const std::string err = sock.open(o.can, o.rcvbuf);
        if (!err.empty()) {
            fprintf(stderr, "sim: %s\n", err.c_str());
            return EXIT_RUNTIME;
        }
        sim::NodeParams np;
        np.rate_hz = o.rate_hz;
        np.lockstep = o.lockstep;
        np.emcy_on_contact = o.emcy_on_contact;
        np.initial_grip_width_m = o.gripper_width_m;
        np.heartbeat_timeout_s = o.heartbeat_timeout_s > 0 ? o.heartbeat_timeout_s
                                 : (o.lockstep ? UR5E_CAN_LOCKSTEP_HEARTBEAT_TIMEOUT_MS / 1000.0 : UR5E_CAN_HEARTBEAT_TIMEOUT_MS / 1000.0);
        try {
            node.reset(new sim::Node(w, np, wall_now_s()));
        } catch (const std::exception &e) {
            fprintf(stderr, "%s\n", e.what());
            return EXIT_USAGE;
        }
        tele.node = node.get();
        node->set_tick_hook(&tele);
        node->set_heartbeats_external();
    }
    // Heartbeats on their own thread, paced by CLOCK_MONOTONIC: a long
    // physics tick (an emulator, a heavy contact scene) never delays them.
    std::atomic<bool> hb_stop{false};
    std::atomic<long long> hb_sent{0}, hb_errors{0}, id_sent{0};
    std::thread hb_thread;
    if (node) {
        hb_thread = std::thread([&]() {
            const long long period_ns = 1000000000LL / UR5E_CAN_HEARTBEAT_RATE_HZ;
            struct timespec next;
            clock_gettime(CLOCK_MONOTONIC, &next);
            while (!hb_stop.load() && !sig_stop_received) {
                struct can_frame f[SIM_NODE_HB_FRAMES_MAX];
                const int nf = node->heartbeat_frames(f);
                if (nf >= 0) {
                    for (int k = 0; k < nf; k++) {
                        if (sock.send_raw(f[k]) != 0)
                            hb_errors++;
                        else if (k < 2)
                            hb_sent++;
                        else
                            id_sent++;   // the arm's model report
                    }
                } else {
                    hb_errors++;
                }
                long long ns = (long long)next.tv_nsec + period_ns;
                next.tv_sec += (time_t)(ns / 1000000000LL);
                next.tv_nsec = (long)(ns % 1000000000LL);
                while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR && !hb_stop.load()) {
                }
            }
        });
    }
    if (!o.quiet)
        fprintf(stderr, "sim: %s: %d pieces, %s on %s, rate %d Hz (%d steps/tick), rcvbuf %d bytes\n",
                o.scene.c_str(), w.num_pieces(), o.no_can ? "no bus" : (o.lockstep ? "lockstep" : "real time"),
                o.no_can ? "-" : o.can.c_str(), o.rate_hz, node ? node->steps_per_tick() : 0, sock.rcvbuf_bytes());

    std::string end_reason = "signal";
    std::string runtime_error;
    double realtime_next = wall_now_s();
    long long realtime_skips = 0;

    if (o.no_can) {
        // Free run: the arm holds home; as fast as the machine allows.
        const long n = std::lround(o.duration_s / w.params().step_s);
        for (long k = 0; k < n && !sig_stop_received; k++) {
            w.step();
            if (tele.lcm) lcm.update(w, nullptr, 0, wall_now_s());
        }
        end_reason = sig_stop_received ? "signal" : "duration";
    } else {
        sim::Node &nd = *node;
        struct pollfd pfd = {sock.fd(), POLLIN, 0};
        while (!sig_stop_received) {
            double now = wall_now_s();
            double wake = nd.next_deadline_s();
            if (!o.lockstep) wake = std::min(wake, realtime_next);
            double wait = std::min(std::max(0.0, wake - now), MAX_POLL_WAIT_S);
            struct timespec ts;
            ts.tv_sec = (time_t)wait;
            ts.tv_nsec = (long)((wait - (double)ts.tv_sec) * 1e9);
            const int pr = ppoll(&pfd, 1, &ts, nullptr);
            if (pr < 0 && errno != EINTR) {
                runtime_error = std::string("ppoll(") + o.can + "): " + strerror(errno);
                break;
            }
            // A hang-up (fd: link, the peer left) is read as end of file below,
            // after the frames still queued (the executive's last heartbeat).
            // So is POLLERR: an fd link whose peer left with our frames unread
            // reports ECONNRESET (read past by recv), and any other socket
            // error comes back from recv itself.
            if (pr > 0 && (pfd.revents & POLLNVAL)) {
                runtime_error = "CAN socket on " + o.can + ": error or hang-up (revents " + std::to_string(pfd.revents) + ")";
                break;
            }
            // Drain everything queued (lockstep ticks run inside on_frame).
            struct can_frame f;
            std::string err;
            int rr;
            // Lockstep: wall-clock duties between frames too (ticks run inside
            // on_frame). The heartbeats have their own thread.
            // In real time the timeouts are judged only after the queue is
            // drained: after the sim was descheduled its oldest frames are
            // old, and the SYNCs queued behind them are not late (a false
            // SETPOINT_TIMEOUT, EMCY 0x8250, after a 50 ms stall of the sim).
            while ((rr = sock.recv(&f, &err)) == 1) {
                const double t = wall_now_s();
                nd.on_frame(f, t, sock);
                if (o.lockstep) nd.poll(t, sock);
            }
            // An fd: link closes when the executive leaves; after it announced
            // the end of the plan that is the normal end, not an error.
            if (rr < 0 && !(o.exit_at_end && nd.end_of_plan())) {
                runtime_error = err;
                break;
            }
            now = wall_now_s();
            nd.rx_overrun(sock.dropped_total(), sock);
            nd.poll(now, sock);
            if (!o.lockstep) {
                // Physics paced by the wall clock, one step per step_s.
                if (now - realtime_next > REALTIME_MAX_LAG_S) {
                    realtime_skips++;
                    realtime_next = now;
                }
                while (now >= realtime_next) {
                    nd.realtime_step(realtime_next, sock);  // the step's slot, also in a catch-up burst
                    realtime_next += w.params().step_s;
                }
            }
            if (o.duration_s > 0 && w.time_s() >= o.duration_s - 1e-9) {
                end_reason = "duration";
                break;
            }
            if (o.exit_at_end && nd.end_of_plan()) {
                end_reason = "end_of_plan";
                break;
            }
            if (o.exit_after_loss_s > 0 && nd.executive_lost() && now - nd.executive_lost_at_s() > o.exit_after_loss_s) {
                end_reason = "executive_lost";
                break;
            }
            if (w.blowup()) break;   // stop answering: the executive faults on the lost feedback
        }
        if (end_reason == "end_of_plan" && o.settle_s > 0 && !sig_stop_received) {
            // The plan is over: let released pieces settle, with the last setpoints held.
            const long n = std::lround(o.settle_s / w.params().step_s);
            for (long k = 0; k < n && !sig_stop_received && !w.blowup(); k++) {
                w.step();
                if (tele.lcm) lcm.update(w, node.get(), tele.mode, wall_now_s());
            }
        }
    }
    hb_stop.store(true);
    if (hb_thread.joinable()) hb_thread.join();
    if (w.blowup()) {
        fprintf(stderr, "sim: error: the simulation blew up at %.3f s: %s\n", w.stats().blowup_time_s, w.blowup());
        end_reason = std::string("blowup: ") + w.blowup();
    } else if (!runtime_error.empty()) {
        fprintf(stderr, "sim: %s\n", runtime_error.c_str());
        end_reason = "error: " + runtime_error;
    } else if (sig_stop_received) {
        end_reason = std::string("signal ") + (sig_stop_received == SIGTERM ? "SIGTERM" : "SIGINT");
    }

    const double wall = wall_now_s() - wall0;
    sim::ReportInfo info;
    info.end_reason = end_reason;
    if (o.perturb_mm >= 0 || o.model.any())
        info.perturbation_json = sim::perturbation_json(o.perturb_mm >= 0 ? &perturb : nullptr,
                                                        o.model.any() ? &o.model : nullptr, sc, wparams);
    if (o.obs_noise_mm > 0 || o.obs_noise_deg > 0) {
        sim::ObservationNoise noise;
        noise.pos_m = o.obs_noise_mm * 1e-3;
        noise.rot_rad = o.obs_noise_deg * M_PI / 180.0;
        info.observation_noise_json = sim::observation_noise_json(noise, o.seed);
    }
    info.mode = o.no_can ? "none" : (o.lockstep ? "lockstep" : "realtime");
    info.wall_time_s = wall;
    info.physics_time_s = w.stats().step_wall_s;
    if (node) {
        const sim::NodeCounters &c = node->counters();
        info.counters = {{"can_rx_frames", c.rx_frames},
                         {"can_rx_rejected", c.rx_rejected},
                         {"can_rx_ignored", c.rx_ignored},
                         {"can_rx_bad_size", sock.bad_size()},
                         {"can_rx_dropped_kernel", (long long)sock.dropped_total()},
                         {"can_tx_frames", c.tx_frames + hb_sent.load() + id_sent.load()},
                         {"heartbeats_sent", hb_sent.load()},
                         {"heartbeat_tx_errors", hb_errors.load()},
                         {"can_tx_errors", c.tx_errors},
                         {"can_tx_retries", sock.tx_retries()},
                         {"can_encode_errors", c.encode_errors},
                         {"sync_frames", c.sync_count},
                         {"ticks", c.ticks},
                         {"stale_setpoints", c.stale_setpoints},
                         {"duplicate_syncs", c.duplicate_syncs},
                         {"missing_setpoints", c.missing_setpoints},
                         {"emcy_sent", c.emcy_sent},
                         {"realtime_skips", realtime_skips},
                         {"end_of_plan", node->end_of_plan() ? 1 : 0}};
    }
    if (tele.lcm) {
        info.counters.push_back({"lcm_published", lcm.published()});
        info.counters.push_back({"lcm_errors", lcm.publish_errors()});
    }
    int rc = w.blowup() ? EXIT_BLOWUP : runtime_error.empty() ? 0 : EXIT_RUNTIME;
    if (!o.report.empty()) {
        const std::string err = sim::write_report(w, info, o.report);
        if (!err.empty()) {
            fprintf(stderr, "sim: report: %s\n", err.c_str());
            rc = EXIT_RUNTIME;
        }
    } else {
        w.monitor().finish();
    }
    if (!o.quiet)
        fprintf(stderr, "sim: %s after %.3f s sim / %.3f s wall (x%.1f); unplanned contacts %ld%s%s\n",
                end_reason.c_str(), w.time_s(), wall, wall > 0 ? w.time_s() / wall : 0.0, w.monitor().unplanned_total(),
                o.report.empty() ? "" : "; report ", o.report.c_str());
    return rc;
}
