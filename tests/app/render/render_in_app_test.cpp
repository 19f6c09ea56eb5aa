// The pitfall of DESIGN.md: Qt's GUI library links libOpenGL, so inside the app process the
// OSMesa renderer must reach OpenGL through OSMesaGetProcAddress. A frame rendered here, with a
// QApplication alive, must show the scene, not a blank buffer.
#include <QApplication>
#include <QSet>
#include <QTest>

#include "app/run/vector_state.h"
#include "nodes/register_all.h"
#include "sims/render/scene_source.h"
#include "sims/render/renderer.h"

using namespace skygraph;

class RenderInAppTest : public QObject {
  Q_OBJECT

 private slots:
  void theHumanoidRendersInsideTheAppProcess() {
    app::clearUpperVectorState();
    NodeRegistry registry;
    registerAllNodes(registry);
    auto robot = registry.create("Humanoid");
    robot->reset();
    render::Scene scene;
    dynamic_cast<const render::SceneSource&>(*robot).appendScene(scene);
    render::Camera cam;
    cam.distance = scene.view_distance;
    render::Renderer renderer(320, 240);
    const render::Image img = renderer.render(scene, cam);
    QCOMPARE(img.width, 320);
    QSet<quint32> colors;
    for (size_t i = 0; i + 3 < img.rgba.size(); i += 4 * 7)
      colors.insert((quint32(img.rgba[i]) << 16) | (quint32(img.rgba[i + 1]) << 8) | img.rgba[i + 2]);
    QVERIFY2(colors.size() > 100, "the frame is blank or nearly so");
  }
};

QTEST_MAIN(RenderInAppTest)
#include "render_in_app_test.moc"
