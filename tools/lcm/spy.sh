#!/usr/bin/env bash
# lcm-spy with the project's types, and a headless screenshot of it.
#   tools/lcm/spy.sh jar BUILD_DIR              build BUILD_DIR/lcm/ujlcm_types.jar (javac, lcm.jar)
#   tools/lcm/spy.sh spy BUILD_DIR [URL]        start lcm-spy with that jar on CLASSPATH
#   tools/lcm/spy.sh screenshot BUILD_DIR PNG   in a private network namespace and an Xvfb display:
#                                               node + host running, lcm-spy, one message viewer
#                                               opened, the screen saved as PNG (java.awt.Robot)
set -euo pipefail
policy=${UJ_LCM_POLICY:-none_d100}  # the onboard policy (libuavjam/policies/<name>.h)
cmd=$1; build=$2
site=$(.venv/bin/python -c 'import lcm, os; print(os.path.dirname(os.path.dirname(lcm.__file__)))')
lcmjar="$site/share/java/lcm.jar"
jar="$build/lcm/ujlcm_types.jar"

case "$cmd" in
jar)
  command -v javac >/dev/null || { echo "lcm_spy: javac not found (make deps installs default-jdk-headless)"; exit 1; }
  rm -rf "$build/lcm/java-classes" && mkdir -p "$build/lcm/java-classes"
  javac -nowarn -cp "$lcmjar" -d "$build/lcm/java-classes" $(find "$build/lcm/java" -name '*.java')
  jar cf "$jar" -C "$build/lcm/java-classes" .
  echo "lcm_spy: $jar"
  ;;
spy)
  url=${3:-${LCM_DEFAULT_URL:-}}
  echo "lcm_spy: lcm-spy ${url:+--lcm-url $url} with $jar (start node and host with the same URL)"
  CLASSPATH="$jar" exec "$site/bin/lcm-spy" ${url:+--lcm-url "$url"}
  ;;
screenshot)
  png=$3
  if [ "${UJ_LCM_NETNS:-}" != 1 ]; then exec unshare -n env UJ_LCM_NETNS=1 bash "$0" "$@"; fi
  ip link set lo up; ip route add 224.0.0.0/4 dev lo
  url='udpm://239.255.76.67:7667?ttl=0'
  shot="$build/lcm/shot"; mkdir -p "$shot"
  cat > "$shot/Shot.java" <<'JAVA'
import java.awt.*;
import java.awt.event.InputEvent;
import java.awt.image.BufferedImage;
import java.io.File;
import javax.imageio.ImageIO;
// Waits, double-clicks a row of lcm-spy's channel table (opens its decoded viewer), saves the screen.
public class Shot {
  public static void main(String[] a) throws Exception {
    Robot r = new Robot();
    Thread.sleep(Integer.parseInt(a[1]));
    int x = Integer.parseInt(a[2]), y = Integer.parseInt(a[3]);
    r.mouseMove(x, y);
    r.mousePress(InputEvent.BUTTON1_DOWN_MASK); r.mouseRelease(InputEvent.BUTTON1_DOWN_MASK);
    Thread.sleep(100);
    r.mousePress(InputEvent.BUTTON1_DOWN_MASK); r.mouseRelease(InputEvent.BUTTON1_DOWN_MASK);
    Thread.sleep(3000);
    Dimension d = Toolkit.getDefaultToolkit().getScreenSize();
    BufferedImage img = r.createScreenCapture(new Rectangle(d));
    ImageIO.write(img, "png", new File(a[0]));
  }
}
JAVA
  javac -d "$shot" "$shot/Shot.java"
  "$build/release/uj_node" --lcm-url "$url" --policy "$policy" >/dev/null 2>&1 & np=$!
  xvfb-run -a -s "-screen 0 1280x800x24" bash -c "
    CLASSPATH='$jar' '$site/bin/lcm-spy' --lcm-url '$url' >/dev/null 2>&1 & sp=\$!
    sleep 4
    '$build/release/uj_host' --lcm-url '$url' --speed 4 --episodes 3 --policy '$policy' --jammer continuous --quiet >/dev/null 2>&1 & hp=\$!
    java -cp '$shot' Shot '$png' 6000 \${UJ_SPY_CLICK_X:-80} \${UJ_SPY_CLICK_Y:-91}
    kill \$sp \$hp"
  kill "$np" 2>/dev/null || true
  wait 2>/dev/null || true
  echo "lcm_spy: $png"
  ;;
*) echo "usage: tools/lcm/spy.sh jar|spy|screenshot BUILD_DIR [URL|PNG]"; exit 2 ;;
esac
