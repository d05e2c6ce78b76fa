// A java agent loaded into the real lcm-spy (Debian's wrapper, started by
// tools/viz/spy.sh) through JDK_JAVA_OPTIONS=-javaagent:spyprobe.jar=DIR.
// It reads what lcm-spy itself shows, so the test checks lcm-spy's own
// decoding instead of a decoder of ours. The test and the probe talk through
// files in DIR:
//   1. the probe waits for the "LCM Spy" window, its channel table and
//      lcm-spy's own listener on it (added after it subscribed), writes
//      DIR/ready;
//   2. the test starts the traffic and writes DIR/open: channel names, one a
//      line. The probe waits until lcm-spy lists every one of them with a
//      nonzero rate (its Hz column, refreshed once a second), double-clicks
//      every decodable row of the table (lcm-spy opens its ObjectPanel viewer
//      of that channel), tiles the windows on the screen, lets them paint,
//      writes DIR/open-live-before.tsv and DIR/open-live-after.tsv (the table
//      right before and right after the clicks), DIR/objects-live.tsv (as
//      objects.tsv below), DIR/live.tsv (the table then), then DIR/opened. The test takes its screenshot while the
//      traffic still flows;
//   3. the test ends the traffic and writes DIR/go. The probe opens the
//      viewer of every channel that came after step 2 (DIR/open-end-*.tsv),
//      writes DIR/table.tsv and DIR/objects.tsv: for each viewer, the object
//      its ObjectPanel displays (field "o"), one line per public instance
//      field: channel, field, value (arrays flattened, elements separated by
//      one space); then DIR/dumped. The test kills the JVM.
// A table file has channel, type column, Num Msgs, Hz, errors (Undecodable),
// as lcm-spy's table model returns them: the text the table draws.
// Every failure is written to DIR/error and printed; nothing here decides
// pass or fail.
import java.awt.Component;
import java.awt.Container;
import java.awt.Frame;
import java.awt.event.MouseEvent;
import java.io.File;
import java.io.IOException;
import java.io.PrintWriter;
import java.lang.reflect.Array;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.util.ArrayList;
import java.util.LinkedHashSet;
import java.util.List;
import java.util.Set;
import javax.swing.JFrame;
import javax.swing.JTable;
import javax.swing.SwingUtilities;
import javax.swing.table.TableModel;

public class SpyProbe {
    static final long POLL_MS = 100;
    static final long WAIT_WINDOW_MS = 120_000;  // lcm-spy start-up on a loaded machine
    static final long WAIT_OPEN_MS = 300_000;    // the test's set-up of the traffic
    static final long WAIT_LIVE_MS = 60_000;     // every awaited channel listed with a rate
    // The rest of the traffic: a slowed live replay on a loaded machine took 420 s,
    // so the bound is the runner's per-program limit (tests/run.sh TEST_TIMEOUT).
    static final long WAIT_GO_MS = 900_000;
    static final long WAIT_VIEWERS_MS = 20_000;  // lcm-spy opens a viewer per double-click
    static final long PAINT_MS = 1500;           // viewers paint; the Hz column refreshes once a second
    static final int TILE_W = 640, TILE_H = 600, TILE_COLS = 3;  // 3 x 2 tiles fill the 1920x1200 screen
    // lcm-spy's table model columns (lcm.spy.Spy.ChannelTableModel)
    static final int COL_CHANNEL = 0, COL_TYPE = 1, COL_NUM_MSGS = 2, COL_HZ = 3, COL_ERRORS = 7;

    public static void premain(String args) {
        final File dir = new File(args == null ? "." : args);
        Thread t = new Thread(() -> {
            try {
                run(dir);
            } catch (Throwable e) {
                fail(dir, e.toString());
            }
        }, "SpyProbe");
        t.setDaemon(true);
        t.start();
    }

    static void fail(File dir, String why) {
        System.err.println("SpyProbe: " + why);
        write(new File(dir, "error"), why + "\n");
    }

    static void write(File f, String text) {
        try {
            File tmp = new File(f.getPath() + ".tmp");
            Files.write(tmp.toPath(), text.getBytes(StandardCharsets.UTF_8));
            if (!tmp.renameTo(f)) throw new IOException("rename " + tmp + " -> " + f);
        } catch (IOException e) {
            System.err.println("SpyProbe: cannot write " + f + ": " + e);
        }
    }

    static JFrame findFrame(String title) {
        for (Frame f : Frame.getFrames())
            if (f instanceof JFrame && f.isVisible() && title.equals(f.getTitle())) return (JFrame) f;
        return null;
    }

    static <T> T findComponent(Component c, Class<T> cls) {
        if (cls.isInstance(c)) return cls.cast(c);
        if (c instanceof Container)
            for (Component k : ((Container) c).getComponents()) {
                T r = findComponent(k, cls);
                if (r != null) return r;
            }
        return null;
    }

    static Component findByClassName(Component c, String name) {
        if (c.getClass().getName().equals(name)) return c;
        if (c instanceof Container)
            for (Component k : ((Container) c).getComponents()) {
                Component r = findByClassName(k, name);
                if (r != null) return r;
            }
        return null;
    }

    static String valueText(Object v) {
        if (v == null) return "null";
        if (v.getClass().isArray()) {
            StringBuilder sb = new StringBuilder();
            int n = Array.getLength(v);
            for (int i = 0; i < n; i++) {
                if (i > 0) sb.append(' ');
                sb.append(valueText(Array.get(v, i)));
            }
            return sb.toString();
        }
        // tabs and newlines would break the TSV; LCM strings here have none
        return v.toString().replace('\t', ' ').replace('\n', ' ');
    }

    /** Waits for DIR/NAME; its text, or null (and DIR/error) after limitMs. */
    static String waitFile(File dir, String name, long limitMs) throws Exception {
        File f = new File(dir, name);
        long t0 = System.currentTimeMillis();
        while (!f.exists()) {
            if (System.currentTimeMillis() - t0 > limitMs) {
                fail(dir, "no " + f + " within " + limitMs + " ms");
                return null;
            }
            Thread.sleep(POLL_MS);
        }
        return new String(Files.readAllBytes(f.toPath()), StandardCharsets.UTF_8);
    }

    /** The table as TSV; call on the event dispatch thread. */
    static String tableText(JTable tab) {
        StringBuilder tsv = new StringBuilder("channel\ttype\tnum_msgs\thz\terrors\n");
        TableModel m = tab.getModel();
        for (int r = 0; r < m.getRowCount(); r++)
            tsv.append(m.getValueAt(r, COL_CHANNEL)).append('\t').append(m.getValueAt(r, COL_TYPE)).append('\t')
               .append(m.getValueAt(r, COL_NUM_MSGS)).append('\t').append(String.valueOf(m.getValueAt(r, COL_HZ)).trim())
               .append('\t').append(m.getValueAt(r, COL_ERRORS)).append('\n');
        return tsv.toString();
    }

    /** The table as TSV, read on the event dispatch thread. */
    static String tableTsv(JTable tab) throws Exception {
        final String[] text = new String[1];
        SwingUtilities.invokeAndWait(() -> text[0] = tableText(tab));
        return text[0];
    }

    /** Channels of the awaited set that lcm-spy does not list with a nonzero rate yet. */
    static List<String> notLive(JTable tab, Set<String> awaited) throws Exception {
        final List<String> missing = new ArrayList<>(awaited);
        SwingUtilities.invokeAndWait(() -> {
            TableModel m = tab.getModel();
            for (int r = 0; r < m.getRowCount(); r++) {
                double hz;
                try {
                    hz = Double.parseDouble(String.valueOf(m.getValueAt(r, COL_HZ)).trim());
                } catch (NumberFormatException e) {
                    hz = 0;
                }
                if (hz > 0) missing.remove(String.valueOf(m.getValueAt(r, COL_CHANNEL)));
            }
        });
        return missing;
    }

    /**
     * Opens lcm-spy's viewer of every channel in the table that has none yet
     * (a double-click, as a person would), waits for the windows and tiles
     * them: the main window in slot 0, the viewers after it in table order.
     */
    static List<JFrame> openViewers(File dir, String name, JFrame mainF, JTable tab, Set<String> opened) throws Exception {
        final List<String> channels = new ArrayList<>();
        final String[] around = new String[2];
        SwingUtilities.invokeAndWait(() -> {
            mainF.setBounds(0, 0, TILE_W, TILE_H);
            // The table right before and right after the clicks (lcm-spy
            // builds each viewer inside its click handler, on this thread):
            // lcm-spy's receive thread hands a message to a viewer that is
            // not in its frame yet as a NullPointerException, which it counts
            // as undecodable; the test tells those from decoding errors.
            around[0] = tableText(tab);
            TableModel m = tab.getModel();
            for (int r = 0; r < m.getRowCount(); r++) {
                String ch = String.valueOf(m.getValueAt(r, COL_CHANNEL));
                // no viewer for what lcm-spy cannot decode ("?? fingerprint",
                // e.g. lcm's LCM_SELF_TEST): it would stay empty
                if (String.valueOf(m.getValueAt(r, COL_TYPE)).startsWith("??")) continue;
                channels.add(ch);
                if (opened.contains(ch)) continue;
                // the table's model is lcm-spy's sorter: its row r is the row drawn at r
                java.awt.Rectangle cell = tab.getCellRect(r, 0, true);
                int x = cell.x + 5, y = cell.y + cell.height / 2;
                long now = System.currentTimeMillis();
                // lcm-spy opens a viewer on a click event with click count 2
                tab.dispatchEvent(new MouseEvent(tab, MouseEvent.MOUSE_CLICKED, now, 0, x, y, 2, false, MouseEvent.BUTTON1));
                opened.add(ch);
            }
            around[1] = tableText(tab);
        });
        write(new File(dir, name + "-before.tsv"), around[0]);
        write(new File(dir, name + "-after.tsv"), around[1]);
        long tv = System.currentTimeMillis();
        List<JFrame> viewers = new ArrayList<>();
        while (true) {
            viewers.clear();
            for (String ch : channels) {
                JFrame f = findFrame(ch);
                if (f != null) viewers.add(f);
            }
            if (viewers.size() == channels.size() || System.currentTimeMillis() - tv > WAIT_VIEWERS_MS) break;
            Thread.sleep(POLL_MS);
        }
        final List<JFrame> vs = new ArrayList<>(viewers);
        SwingUtilities.invokeAndWait(() -> {
            int slot = 1;  // slot 0: the main window
            for (JFrame f : vs) {
                f.setBounds((slot % TILE_COLS) * TILE_W, (slot / TILE_COLS) * TILE_H, TILE_W, TILE_H);
                slot++;
            }
        });
        Thread.sleep(PAINT_MS);
        return vs;
    }

    /** What each viewer's ObjectPanel displays (its field "o"), as TSV. */
    static String objectsTsv(List<JFrame> vs) throws Exception {
        StringBuilder obj = new StringBuilder("channel\tfield\tvalue\n");
        for (JFrame f : vs) {
            Component panel = findByClassName(f, "lcm.spy.ObjectPanel");
            if (panel == null) { obj.append(f.getTitle()).append("\t#error\tno ObjectPanel\n"); continue; }
            Field of = panel.getClass().getDeclaredField("o");
            of.setAccessible(true);
            Object o = of.get(panel);
            if (o == null) { obj.append(f.getTitle()).append("\t#error\tObjectPanel shows no object\n"); continue; }
            obj.append(f.getTitle()).append("\t#class\t").append(o.getClass().getName()).append('\n');
            for (Field fl : o.getClass().getFields()) {
                if (Modifier.isStatic(fl.getModifiers())) continue;
                obj.append(f.getTitle()).append('\t').append(fl.getName()).append('\t').append(valueText(fl.get(o))).append('\n');
            }
        }
        return obj.toString();
    }

    static void run(File dir) throws Exception {
        long t0 = System.currentTimeMillis();
        JFrame main = null;
        JTable table = null;
        while (table == null) {
            if (System.currentTimeMillis() - t0 > WAIT_WINDOW_MS) {
                fail(dir, "no visible 'LCM Spy' window with a JTable after " + WAIT_WINDOW_MS + " ms");
                return;
            }
            Thread.sleep(POLL_MS);
            main = findFrame("LCM Spy");
            JTable t = main == null ? null : findComponent(main, JTable.class);
            // lcm-spy adds its mouse listener to the table after subscribeAll():
            // once it is there, messages are received.
            if (t != null)
                for (java.awt.event.MouseListener ml : t.getMouseListeners())
                    if (ml.getClass().getName().startsWith("lcm.spy.Spy$")) table = t;
        }
        write(new File(dir, "ready"), "window after " + (System.currentTimeMillis() - t0) + " ms\n");

        // 2. live: every awaited channel listed with a nonzero rate, viewers open
        String open = waitFile(dir, "open", WAIT_OPEN_MS);
        if (open == null) return;
        Set<String> awaited = new LinkedHashSet<>();
        for (String line : open.split("\n"))
            if (!line.trim().isEmpty()) awaited.add(line.trim());
        long tl = System.currentTimeMillis();
        List<String> missing = notLive(table, awaited);
        while (!missing.isEmpty()) {
            if (System.currentTimeMillis() - tl > WAIT_LIVE_MS) {
                fail(dir, "after " + WAIT_LIVE_MS + " ms lcm-spy lists no nonzero rate for " + String.join(", ", missing)
                     + "; its table: " + tableTsv(table).replace('\n', ';'));
                return;
            }
            Thread.sleep(POLL_MS);
            missing = notLive(table, awaited);
        }
        Set<String> opened = new LinkedHashSet<>();
        List<JFrame> vs = openViewers(dir, "open-live", main, table, opened);
        write(new File(dir, "objects-live.tsv"), objectsTsv(vs));
        write(new File(dir, "live.tsv"), tableTsv(table));
        write(new File(dir, "opened"), "live after " + (System.currentTimeMillis() - tl) + " ms, viewers " + vs.size() + "\n");

        // 3. final: the table and what each viewer shows
        if (waitFile(dir, "go", WAIT_GO_MS) == null) return;
        vs = openViewers(dir, "open-end", main, table, opened);
        write(new File(dir, "table.tsv"), tableTsv(table));
        write(new File(dir, "objects.tsv"), objectsTsv(vs));
        write(new File(dir, "dumped"), "viewers " + vs.size() + " of " + opened.size() + "\n");
    }
}
