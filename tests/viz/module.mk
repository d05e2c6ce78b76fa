# tests/viz: the visualisation tools on small real inputs, and lcm-spy.
VIZ_TEST_DIR  := $(BUILD)/tests/viz
VIZ_PROBE_JAR := $(VIZ_TEST_DIR)/spyprobe.jar

# The java agent the lcm-spy test loads into lcm-spy (tests/viz/SpyProbe.java).
$(VIZ_PROBE_JAR): tests/viz/SpyProbe.java
	@rm -rf $(VIZ_TEST_DIR)/probe-classes && mkdir -p $(VIZ_TEST_DIR)/probe-classes
	javac -nowarn -encoding UTF-8 -d $(VIZ_TEST_DIR)/probe-classes $<
	printf 'Premain-Class: SpyProbe\n' >$(VIZ_TEST_DIR)/probe-manifest.txt
	jar cfm $@.tmp $(VIZ_TEST_DIR)/probe-manifest.txt -C $(VIZ_TEST_DIR)/probe-classes .
	@mv $@.tmp $@

TESTS     += tests/viz/test_viz_tools.sh tests/viz/test_spy.sh tests/viz/test_estop.sh tests/viz/test_viewer.sh
TEST_DEPS += $(VIZ_DEPS) $(VIZ_PROBE_JAR) $(VM_STAMP)
